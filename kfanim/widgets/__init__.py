"""The explorers: ipywidgets front-ends over the core, one class each.

Each ``*_explorer(...)`` function builds and returns an explorer; display it as the last
expression of a cell. Importing this package loads matplotlib, ipywidgets (and, for the 3D
explorers, pyvista on first use).
"""

from __future__ import annotations

from ._base import EditRefused, Explorer, guarded, transaction
from .application import *  # noqa: F403
from .application import __all__ as _application_all
from .curves import *  # noqa: F403
from .curves import __all__ as _curves_all
from .orientation import *  # noqa: F403
from .orientation import __all__ as _orientation_all

__all__ = [
    "EditRefused",
    "Explorer",
    "guarded",
    "transaction",
    *_curves_all,
    *_orientation_all,
    *_application_all,
]
