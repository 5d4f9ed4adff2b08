"""The static figures of lesson 04 (global methods: polynomial, Bézier, B-spline), drawn with
``kfanim.plot``'s colours and style; offered as ``kf.plot.<name>`` too."""

from __future__ import annotations

__all__: list[str] = []
