"""The three layers (DESIGN.md): core -> views -> widgets, imports in one direction only.

- ``import kfanim`` loads the core alone: no matplotlib, pyvista, vtk, ipywidgets or scipy.
- The core modules import numpy, the standard library and other core modules, nothing else
  (checked on their source, so an import inside a function counts too).
- The views (plot.py, figures.py, scene.py, canvas.py) never import the widgets or the studio.
"""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "kfanim"
CORE = (
    "curves",
    "tangents",
    "bases",
    "rotations",
    "quaternions",
    "orientation_spline",
    "matrix_interpolation",
    "timing",
    "keyframes",
    "animation_format",
    "mesh",
    "_mesh_limits",
    "_ply",
    "_keyframe_checks",
    "_track_curves",
    "_validate",
    "_rotation_checks",
    "_curve_protocol",
)
PUBLIC_CORE = tuple(name for name in CORE if not name.startswith("_"))
VIEWS = (
    "plot",
    "figures",
    "figures_global",
    "figures_orientation",
    "scene",
    "scene_parts",
    "surface",
    "canvas",
    "vector_layer",
    "gltf",
)
HEAVY = (
    "matplotlib",
    "pyvista",
    "vtk",
    "vtkmodules",
    "ipywidgets",
    "scipy",
    "IPython",
    "trame",
    "anywidget",
)


def imported_modules(path: Path) -> list[tuple[int, str]]:
    """(line, absolute module name) of every import in a module of the kfanim package."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0:
                found.append((node.lineno, node.module))
            else:  # relative: "from . import curves" or "from .curves import Linear"
                parts = ["kfanim", *path.relative_to(PACKAGE).parent.parts]
                parent = ".".join(parts[: len(parts) - (node.level - 1)])
                base = ".".join([parent, node.module] if node.module else [parent])
                if node.module:
                    found.append((node.lineno, base))
                else:
                    found += [(node.lineno, f"{base}.{alias.name}") for alias in node.names]
    return sorted(found)


def test_import_kfanim_loads_no_view_or_widget_library():
    code = (
        "import json, sys, kfanim; "
        f"heavy = {HEAVY!r}; "
        "print(json.dumps(sorted({m.split('.')[0] for m in sys.modules} & set(heavy))))"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60
    )
    assert json.loads(result.stdout) == [], "import kfanim must load the core (numpy) only"


def test_the_view_and_widget_modules_still_load_lazily():
    code = "import sys, kfanim; kfanim.plot; print('matplotlib' in sys.modules)"
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60
    )
    assert result.stdout.strip() == "True"


@pytest.mark.parametrize("name", CORE)
def test_core_module_imports_numpy_and_the_standard_library_only(name):
    path = PACKAGE / f"{name}.py"
    allowed_core = {f"kfanim.{module}" for module in CORE} | {"kfanim"}
    bad = [
        f"line {line}: {module}"
        for line, module in imported_modules(path)
        if module.split(".")[0] not in sys.stdlib_module_names | {"numpy"}
        and module not in allowed_core
        and not any(module.startswith(f"{core}.") for core in allowed_core - {"kfanim"})
    ]
    assert bad == [], f"kfanim/{name}.py is core (numpy and stdlib only) but imports {bad}"


@pytest.mark.parametrize("name", PUBLIC_CORE)
def test_core_module_declares_its_public_names(name):
    """kfanim/__init__.py star-imports each core module, so each must define __all__."""
    tree = ast.parse((PACKAGE / f"{name}.py").read_text())
    targets = [
        target.id
        for node in tree.body
        if isinstance(node, ast.Assign | ast.AnnAssign)
        for target in (node.targets if isinstance(node, ast.Assign) else [node.target])
        if isinstance(target, ast.Name)
    ]
    assert "__all__" in targets


@pytest.mark.parametrize("name", VIEWS)
def test_view_module_does_not_import_widgets(name):
    path = PACKAGE / f"{name}.py"
    if not path.exists():
        pytest.skip(f"kfanim/{name}.py is not written yet")
    bad = [
        f"line {line}: {module}"
        for line, module in imported_modules(path)
        if module.split(".")[:2] in (["kfanim", "widgets"], ["kfanim", "studio"])
    ]
    assert bad == [], f"kfanim/{name}.py is a view; it must not import the widget layer: {bad}"


def test_the_import_checker_sees_relative_and_nested_imports(tmp_path, monkeypatch):
    """The AST check itself: relative, nested and aliased imports are all found."""
    fake = tmp_path / "kfanim"
    (fake / "widgets").mkdir(parents=True)
    source = (
        "import numpy as np\n"
        "from . import widgets\n"
        "from .curves import Linear\n"
        "def f():\n"
        "    import scipy.interpolate\n"
    )
    (fake / "core.py").write_text(source)
    (fake / "widgets" / "x.py").write_text("from .. import plot\nfrom ._base import Explorer\n")
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", fake)
    assert imported_modules(fake / "core.py") == [
        (1, "numpy"),
        (2, "kfanim.widgets"),
        (3, "kfanim.curves"),
        (5, "scipy.interpolate"),
    ]
    assert imported_modules(fake / "widgets" / "x.py") == [
        (1, "kfanim.plot"),
        (2, "kfanim.widgets._base"),
    ]


def test_no_widget_module_imports_the_studio():
    """The Studio is built from the widgets, never the other way round."""
    bad = [
        f"{path.name} line {line}: {module}"
        for path in sorted((PACKAGE / "widgets").glob("*.py"))
        for line, module in imported_modules(path)
        if module == "kfanim.studio" or module.startswith("kfanim.studio.")
    ]
    assert bad == [], f"kfanim/widgets imports the studio: {bad}"


def test_every_module_of_the_studio_package_stays_above_the_core_and_views():
    """kfanim/studio/* may import widgets, views and core; nothing below may import it."""
    importers = [
        f"{path.relative_to(PACKAGE)} line {line}"
        for path in sorted(PACKAGE.glob("*.py"))
        for line, module in imported_modules(path)
        if module.startswith("kfanim.studio")
    ]
    assert importers == [], f"modules below the studio import it: {importers}"
