"""Helpers the widget and Studio tests share (not a test module: pytest does not collect it)."""

from __future__ import annotations


def upload(widget, data: bytes, name: str) -> None:
    """What the browser does with one file in kfanim's upload button (``widgets/_upload.py``):
    a file over ``max_bytes`` is refused there (only its name and size are sent), any other is
    sent in pieces of ``chunk_bytes``."""
    if len(data) > widget.max_bytes:
        widget._handle_custom_msg({"event": "refused", "name": name, "size": len(data)}, [])
        return
    for offset in range(0, max(len(data), 1), widget.chunk_bytes):
        piece = data[offset : offset + widget.chunk_bytes]
        content = {"event": "chunk", "id": 1, "name": name, "size": len(data), "offset": offset}
        widget._handle_custom_msg(content, [memoryview(piece)] if piece else [])
