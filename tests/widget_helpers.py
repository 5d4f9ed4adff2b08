"""Helpers the widget and Studio tests share (not a test module: pytest does not collect it)."""

from __future__ import annotations

import datetime


def upload(widget, data: bytes, name: str) -> None:
    """What the browser does: set the FileUpload's value (one file)."""
    widget.value = (
        {
            "name": name,
            "type": "application/octet-stream",
            "size": len(data),
            "content": memoryview(data),
            "last_modified": datetime.datetime(2024, 1, 1, tzinfo=datetime.UTC),
        },
    )
