"""environment.yml (conda-forge) and binder/environment.yml stay in step with pyproject.toml.

pyproject.toml is the source: its dependencies plus the "lessons" and "test" extras must appear
in environment.yml with the same version ranges, and nothing else may (apart from python and
pip). binder/environment.yml is the same list without the "pip: -e ." section, with python
pinned to one minor version for repo2docker.
"""

from __future__ import annotations

import copy
import re
import tomllib
from pathlib import Path

import pytest
import yaml
from packaging.requirements import Requirement

REPO = Path(__file__).resolve().parents[1]
EXTRAS = ("lessons", "test")

# PyPI name (with extras) -> conda-forge names. The first conda-forge name carries the minimum
# version; the others are what the PyPI extra pulls in and are listed without a version.
PYPI_TO_CONDA = {
    # pyvista's "jupyter" extra is the trame viewer; conda-forge has no extras, so name them.
    "pyvista[jupyter]": ["pyvista", "trame", "trame-vtk", "trame-vuetify"],
    # conda-forge's "matplotlib" adds the Qt GUI; "matplotlib-base" is the library alone.
    "matplotlib": ["matplotlib-base"],
    # conda-forge names the Python package after its repository.
    "playwright": ["playwright-python"],
}
# Conda entries that have no PyPI counterpart in pyproject.toml.
CONDA_ONLY = {"python", "pip"}


def normalize(name: str) -> str:
    """PEP 503 normal form: lower case, runs of -_. become one dash."""
    return re.sub(r"[-_.]+", "-", name).lower()


def pypi_requirements(pyproject: dict) -> dict[str, str | None]:
    """conda-forge name -> version range expected (">=min" or ">=min,<max"), from pyproject."""
    project = pyproject["project"]
    lines = list(project["dependencies"])
    for extra in EXTRAS:
        lines += project["optional-dependencies"][extra]
    expected: dict[str, str | None] = {}
    for line in lines:
        requirement = Requirement(line)
        key = normalize(requirement.name)
        if requirement.extras:
            key += "[" + ",".join(sorted(requirement.extras)) + "]"
        minimum = [spec.version for spec in requirement.specifier if spec.operator == ">="]
        below = [spec.version for spec in requirement.specifier if spec.operator == "<"]
        names = PYPI_TO_CONDA.get(key, [normalize(requirement.name)])
        expected[names[0]] = (minimum[0] + (f",<{below[0]}" if below else "")) if minimum else None
        for extra_name in names[1:]:
            expected.setdefault(extra_name, None)
    return expected


def conda_requirements(environment: dict) -> dict[str, str | None]:
    """conda package name -> version range ('>=min' or '>=min,<max'), pip and python left out."""
    found: dict[str, str | None] = {}
    for entry in environment["dependencies"]:
        if isinstance(entry, dict):  # the "pip:" section
            continue
        match = re.fullmatch(
            r"\s*([A-Za-z0-9_.\-]+)\s*(?:(>=|=|==)\s*([\w.*]+)(,<[\w.]+)?)?\s*", entry
        )
        if match is None:
            raise ValueError(f"environment entry {entry!r} is not 'name' or 'name>=version'")
        name, operator, version, below = match.groups()
        if below and version:
            version += below
        if normalize(name) in CONDA_ONLY:
            continue
        if operator not in (None, ">="):
            raise ValueError(f"environment entry {entry!r} pins a version; use 'name>=version'")
        found[normalize(name)] = version
    return found


def drift(expected: dict[str, str | None], found: dict[str, str | None]) -> list[str]:
    """Every difference between the two, one line each (empty when they agree)."""
    problems = [
        f"{name} is in pyproject.toml but not in the environment"
        for name in expected
        if name not in found
    ]
    problems += [
        f"{name} is in the environment but not in pyproject.toml"
        for name in found
        if name not in expected
    ]
    problems += [
        f"{name}: versions >={found[name]} in the environment, >={expected[name]} in pyproject.toml"
        for name in expected
        if name in found and found[name] != expected[name]
    ]
    return problems


def load_yaml(path: Path) -> dict:
    return yaml.safe_load(path.read_text())


@pytest.fixture(scope="module")
def pyproject():
    return tomllib.loads((REPO / "pyproject.toml").read_text())


@pytest.fixture(scope="module")
def environment():
    return load_yaml(REPO / "environment.yml")


def python_spec(environment: dict) -> str:
    return next(e for e in environment["dependencies"] if isinstance(e, str) and "python" in e)


def test_environment_names_the_same_packages_and_versions(pyproject, environment):
    assert drift(pypi_requirements(pyproject), conda_requirements(environment)) == []


def test_environment_is_conda_forge_and_installs_kfanim(pyproject, environment):
    assert environment["name"] == "kfanim"
    assert environment["channels"] == ["conda-forge"]
    assert {"pip": ["-e ."]} in environment["dependencies"]
    minimum = pyproject["project"]["requires-python"].removeprefix(">=")
    assert python_spec(environment).replace(" ", "") == f"python>={minimum}"


def test_binder_environment_is_the_root_one_without_the_pip_section(environment):
    binder = load_yaml(REPO / "binder" / "environment.yml")
    assert conda_requirements(binder) == conda_requirements(environment)
    assert binder["channels"] == environment["channels"]
    assert not any(isinstance(entry, dict) for entry in binder["dependencies"])
    # repo2docker reads "python=X.Y" to choose the Python it builds; it must meet the minimum.
    pinned = re.fullmatch(r"python=(\d+)\.(\d+)", python_spec(binder))
    minimum = re.search(r"(\d+)\.(\d+)", python_spec(environment))
    assert pinned, f"binder/environment.yml must pin python=X.Y, not {python_spec(binder)!r}"
    assert tuple(map(int, pinned.groups())) >= tuple(map(int, minimum.groups()))


def test_drift_is_detected(pyproject, environment):
    """The check itself: a removed, an added and a changed package are each reported."""
    changed = copy.deepcopy(environment)
    deps = changed["dependencies"]
    deps.remove("scipy>=1.12")
    deps[deps.index("numpy>=1.26")] = "numpy>=2.0"
    deps.insert(0, "pandas>=2")
    deps.remove("trame-vtk")
    problems = drift(pypi_requirements(pyproject), conda_requirements(changed))
    assert sorted(problems) == [
        "numpy: versions >=2.0 in the environment, >=1.26 in pyproject.toml",
        "pandas is in the environment but not in pyproject.toml",
        "scipy is in pyproject.toml but not in the environment",
        "trame-vtk is in pyproject.toml but not in the environment",
    ]


def test_drift_in_pyproject_is_detected(pyproject, environment):
    changed = copy.deepcopy(pyproject)
    changed["project"]["optional-dependencies"]["test"].append("Pytest_Timeout>=2")
    lessons = changed["project"]["optional-dependencies"]["lessons"]
    lessons[lessons.index("matplotlib>=3.8,<3.12")] = "matplotlib>=3.9,<3.12"
    lessons[lessons.index("anywidget>=0.9,<0.12")] = "anywidget>=0.9,<0.13"  # a lifted pin
    problems = drift(pypi_requirements(changed), conda_requirements(environment))
    assert sorted(problems) == [
        "anywidget: versions >=0.9,<0.12 in the environment, >=0.9,<0.13 in pyproject.toml",
        "matplotlib-base: versions >=3.8,<3.12 in the environment, >=3.9,<3.12 in pyproject.toml",
        "pytest-timeout is in pyproject.toml but not in the environment",
    ]


def test_a_pinned_conda_version_is_refused():
    with pytest.raises(ValueError, match=r"'numpy=1.26' pins a version"):
        conda_requirements({"dependencies": ["numpy=1.26"]})
    with pytest.raises(ValueError, match=r"'numpy<2' is not 'name' or 'name>=version'"):
        conda_requirements({"dependencies": ["numpy<2"]})
