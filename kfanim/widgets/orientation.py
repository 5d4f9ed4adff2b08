"""Placeholder while the module is written (replaced before landing)."""

__all__: list[str] = []
