"""A file-upload button that refuses an oversize file in the browser, before it is sent.

``ipywidgets.FileUpload`` sends the whole file in one comm message, whatever its size: past the
server's websocket limit (10 MiB in Jupyter Server and Voila) the connection drops and every
later upload silently does nothing until the page is reloaded. This button (an anywidget: its
JavaScript is the string ``_ESM`` below, so it works offline) checks ``file.size`` against
``max_bytes`` in the browser and then sends either

- ``{"event": "refused", "name", "size"}``: the file is too large, nothing of it is sent; or
- the file in pieces of at most ``CHUNK_BYTES`` (binary buffers, well under any websocket
  limit): ``{"event": "chunk", "id", "name", "size", "offset"}`` with one buffer each (none for
  an empty file).

The kernel checks again (size, order of the pieces, total) and calls ``on_upload(upload)`` with
one ``Upload`` per file: its ``content`` (bytes), or ``None`` with ``refused`` set. The input is
reset after every file, so the same file can be chosen again, and a refusal changes nothing.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import anywidget
import traitlets

__all__ = ["CHUNK_BYTES", "FileButton", "Upload"]

#: The largest piece of a file in one comm message (the servers refuse messages past 10 MiB).
CHUNK_BYTES = 4 * 1024 * 1024

_ESM = r"""
function render({ model, el }) {
  const label = document.createElement("label");
  label.className = "kfanim-upload jupyter-button widget-button";
  const input = document.createElement("input");
  input.type = "file";
  input.className = "kfanim-upload-input";
  const text = document.createElement("span");
  label.append(input, text);
  el.append(label);
  const show = () => {
    text.textContent = "\u2B06 " + model.get("description");
    label.title = model.get("tooltip") || "";
    input.accept = model.get("accept");
  };
  show();
  model.on("change:description change:tooltip change:accept", show);
  let uploads = 0;
  input.addEventListener("change", async () => {
    const file = input.files && input.files[0];
    if (!file) return;
    const id = ++uploads;
    const limit = model.get("max_bytes");
    try {
      if (file.size > limit) {
        model.send({ event: "refused", name: file.name, size: file.size });
        return;
      }
      const chunk = model.get("chunk_bytes");
      if (file.size === 0) {
        model.send({ event: "chunk", id, name: file.name, size: 0, offset: 0 });
        return;
      }
      label.classList.add("kfanim-uploading");
      for (let offset = 0; offset < file.size; offset += chunk) {
        const piece = await file.slice(offset, offset + chunk).arrayBuffer();
        model.send({ event: "chunk", id, name: file.name, size: file.size, offset },
                   undefined, [piece]);
      }
    } catch (error) {
      model.send({ event: "failed", name: file.name, size: file.size, reason: String(error) });
    } finally {
      label.classList.remove("kfanim-uploading");
      input.value = "";  // the same file can be chosen again
    }
  });
}
export default { render };
"""

_CSS = """
.kfanim-upload { display: inline-flex; align-items: center; cursor: pointer; width: auto;
  padding: 0 10px; position: relative; }
.kfanim-upload-input { position: absolute; width: 1px; height: 1px; opacity: 0; overflow: hidden; }
.kfanim-upload:focus-within { outline: 2px solid #64b5f6; }
.kfanim-uploading { opacity: 0.6; }
"""


@dataclass(frozen=True)
class Upload:
    """One file from the browser: ``content`` (bytes), or None when it was ``refused``."""

    name: str
    size: int
    content: bytes | None = None
    refused: str | None = None  # why: "too large" (refused in the browser) or a transfer error


def _integer(value) -> int | None:
    if isinstance(value, int) and not isinstance(value, bool) and value >= 0:
        return value
    return None


class FileButton(anywidget.AnyWidget):
    """A button that loads one file: ``FileButton("Load mesh", ".obj,.ply", 20_000_000, cb)``.

    ``on_upload(upload)`` gets one ``Upload`` per file chosen (see the module docstring).
    """

    _esm = _ESM
    _css = _CSS
    description = traitlets.Unicode("Load file").tag(sync=True)
    tooltip = traitlets.Unicode("").tag(sync=True)
    accept = traitlets.Unicode("").tag(sync=True)
    max_bytes = traitlets.Int(1_000_000, min=0).tag(sync=True)
    chunk_bytes = traitlets.Int(CHUNK_BYTES, min=1).tag(sync=True)

    def __init__(
        self,
        description: str,
        accept: str,
        max_bytes: int,
        on_upload: Callable[[Upload], object] | None = None,
        **kwargs,
    ) -> None:
        super().__init__(description=description, accept=accept, max_bytes=max_bytes, **kwargs)
        self._handlers: list[Callable[[Upload], object]] = []
        self._parts: list[bytes] = []
        self._receiving: tuple | None = None  # (id, name, size, received) of a file in pieces
        if on_upload is not None:
            self._handlers.append(on_upload)
        self.on_msg(self._on_browser_message)

    @property
    def idle(self) -> bool:
        """True when no file is half received (nothing of a finished or refused one is kept)."""
        return self._receiving is None and not self._parts

    def on_upload(self, handler: Callable[[Upload], object]) -> None:
        """Call ``handler(upload)`` for every file chosen."""
        self._handlers.append(handler)

    def _deliver(self, upload: Upload) -> None:
        self._receiving, self._parts = None, []
        for handler in self._handlers:
            handler(upload)

    def _on_browser_message(self, _widget, content, buffers) -> None:
        if not isinstance(content, dict):
            return
        name = str(content.get("name", "<upload>"))[:1000]
        size = _integer(content.get("size"))
        event = content.get("event")
        if size is None:
            self._deliver(Upload(name, 0, refused="the browser sent no file size"))
        elif event == "refused" or (event == "chunk" and size > self.max_bytes):
            self._deliver(Upload(name, size, refused="too large"))
        elif event == "chunk":
            self._take_chunk(content, name, size, list(buffers or []))
        elif event == "failed":
            reason = str(content.get("reason", "the browser could not read it"))[:300]
            self._deliver(Upload(name, size, refused=reason))

    def _take_chunk(self, content, name: str, size: int, buffers: list) -> None:
        key = (content.get("id"), name, size)
        if self._receiving is None or self._receiving[:3] != key:
            self._receiving, self._parts = (*key, 0), []  # a new file replaces a half one
        received = self._receiving[3]
        if _integer(content.get("offset")) != received or len(buffers) > 1:
            self._deliver(Upload(name, size, refused="its pieces arrived out of order"))
            return
        piece = bytes(buffers[0]) if buffers else b""
        received += len(piece)
        if received > size:
            self._deliver(Upload(name, size, refused="more bytes arrived than the file holds"))
            return
        self._parts.append(piece)
        self._receiving = (*key, received)
        if received == size:
            self._deliver(Upload(name, size, content=b"".join(self._parts)))
