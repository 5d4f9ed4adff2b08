"""The Studio's files: load an animation (JSON) or a mesh (OBJ, PLY, STL), save the animation.

Uploads are refused past ``MAX_ANIMATION_BYTES`` / ``MAX_MESH_BYTES`` with a message that
names the file: in the browser, before the file is sent (``kfanim.widgets._upload.FileButton``
checks its size there), and again in the kernel, with the same message. Downloads are data:
links (they work in Voila and offline).
"""

from __future__ import annotations

import base64
import html
import re
from pathlib import Path

import ipywidgets as widgets

from ..keyframes import Animation, KeyframeError, dumps_animation, loads_animation
from ..mesh import Mesh, load_mesh
from ..widgets._base import _printable
from ..widgets._upload import FileButton, Upload
from .state import check_animation

MESH_SUFFIXES = (".obj", ".ply", ".stl")
MAX_ANIMATION_BYTES = 1_000_000
MAX_MESH_BYTES = 20_000_000


def file_name(name: str) -> str:
    """A safe file name made from an animation's name."""
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("._") or "animation"


def data_link(data: bytes, mime: str, filename: str, label: str) -> str:
    """An HTML anchor that downloads ``data`` (a data: URL: works in Voila and offline)."""
    encoded = base64.b64encode(data).decode("ascii")
    return (
        f'<a class="kfanim-download" download="{html.escape(filename)}" '
        f'href="data:{mime};base64,{encoded}" style="padding:2px 8px;border:1px solid #999;'
        f'border-radius:3px;text-decoration:none">&#11015; {html.escape(label)}</a>'
    )


def _too_large(name: str, size: int, limit: int) -> str:
    return f"{name}: the file is too large: {size:,} bytes; the studio takes at most {limit:,}"


def read_animation(
    data: bytes | Upload, name: str, max_bytes: int = MAX_ANIMATION_BYTES
) -> Animation:
    """The animation in the uploaded ``data``, validated for the studio (a KeyframeError)."""
    if isinstance(data, Upload):
        data = upload_content(data, max_bytes)
    if len(data) > max_bytes:
        raise KeyframeError(_too_large(name, len(data), max_bytes))
    animation = loads_animation(bytes(data), source=name, max_bytes=max_bytes)
    try:
        check_animation(animation)
    except KeyframeError as exc:
        raise KeyframeError(f"{name}: {exc}") from exc
    return animation


def read_mesh(
    data: bytes | Upload, name: str, folder: str, max_bytes: int = MAX_MESH_BYTES
) -> Mesh:
    """The OBJ, PLY or STL mesh in ``data`` (written to ``folder`` for the loader, then gone)."""
    if isinstance(data, Upload):
        data = upload_content(data, max_bytes)
    suffix = Path(name).suffix.lower()
    if suffix not in MESH_SUFFIXES:
        raise ValueError(
            f"{name}: a mesh file must end in {', '.join(MESH_SUFFIXES)}; got {suffix!r}"
        )
    if len(data) > max_bytes:
        raise ValueError(_too_large(name, len(data), max_bytes))
    path = Path(folder) / f"upload{suffix}"
    path.write_bytes(bytes(data))
    try:
        return load_mesh(path)
    except ValueError as exc:
        raise ValueError(str(exc).replace(str(path), name)) from None
    finally:
        path.unlink(missing_ok=True)


def upload_content(upload: Upload, max_bytes: int) -> bytes:
    """The bytes of a file from the browser; a refused one raises the kernel's own message
    (``name: the file is too large: N bytes; the studio takes at most M``)."""
    name = _printable(upload.name)
    if upload.refused == "too large" or upload.size > max_bytes:
        raise KeyframeError(_too_large(name, upload.size, max_bytes))
    if upload.refused is not None or upload.content is None:
        raise KeyframeError(f"{name}: the upload failed: {upload.refused or 'no bytes arrived'}")
    return upload.content


class FileControls:
    """Load animation, Save animation (a link), Load mesh and Bundled default."""

    def __init__(
        self,
        on_animation_upload,
        on_mesh_upload,
        on_default,
        max_animation_bytes: int = MAX_ANIMATION_BYTES,
        max_mesh_bytes: int = MAX_MESH_BYTES,
    ) -> None:
        self.animation_upload = FileButton(
            "Load animation", ".json", max_animation_bytes, on_animation_upload,
            tooltip=f"an animation file (JSON) of at most {max_animation_bytes:,} bytes",
        )  # fmt: skip
        self.mesh_upload = FileButton(
            "Load mesh", ",".join(MESH_SUFFIXES), max_mesh_bytes, on_mesh_upload,
            tooltip=f"a mesh (OBJ, PLY, STL) of at most {max_mesh_bytes:,} bytes",
        )  # fmt: skip
        self.default_button = widgets.Button(
            description="Bundled default", icon="undo", tooltip="the bundled animation and airplane"
        )
        self.default_button.on_click(on_default)
        self.download = widgets.HTML()

    def update_download(self, animation: Animation) -> None:
        """The Save link: the animation as JSON."""
        text = dumps_animation(animation)
        name = file_name(animation.name) + ".json"
        self.download.value = data_link(
            text.encode("utf-8"), "application/json", name, "Save animation (JSON)"
        )
