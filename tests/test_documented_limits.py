"""Every limit the README states is the constant the code enforces (and the reverse)."""

from __future__ import annotations

import re
from pathlib import Path

import kfanim
from kfanim import curves, keyframes, mesh, timing

README = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
MODULES = (keyframes, curves, timing, mesh)
SIZES = {"KiB": 1024, "MiB": 1024**2}


def number(text: str) -> float:
    """README spellings of a number: 86400, 1,000,000, 1e300, 2^17, 32 MiB, 64 KiB."""
    text = text.strip()
    for unit, factor in SIZES.items():
        if text.endswith(unit):
            return float(text[: -len(unit)].strip().replace(",", "")) * factor
    if "^" in text:
        base, power = text.split("^")
        return float(base) ** float(power)
    return float(text.replace(",", ""))


def documented() -> dict[str, list[float]]:
    """``NAME`` = value in prose and | `NAME` | value | in tables (first value of a pair)."""
    found: dict[str, list[float]] = {}
    prose = re.finditer(r"`(M(?:AX|IN)_[A-Z_]+)`\s+=\s+([0-9][0-9,.e^+]*(?: [KM]iB)?)", README)
    table = re.finditer(r"^\| `(M(?:AX|IN)_[A-Z_]+)`[^|]*\| *([0-9][0-9,.e^+]*)", README, re.M)
    for match in (*prose, *table):
        found.setdefault(match[1], []).append(number(match[2].rstrip(".,")))
    return found


def constant(name: str):
    for module in MODULES:
        if hasattr(module, name):
            return getattr(module, name)
    raise AssertionError(f"the README names {name}, which no core module defines")


def test_the_readme_states_the_limits_the_code_enforces():
    stated = documented()
    assert len(stated) >= 20, f"too few limits found in the README: {sorted(stated)}"
    for name, values in stated.items():
        for value in values:
            assert value == constant(name), f"README says {name} = {value}, code {constant(name)}"


def test_every_exported_limit_is_documented():
    stated = documented()
    exported = {name for name in kfanim.__all__ if re.fullmatch(r"M(AX|IN)_[A-Z_]+", name)}
    for module in MODULES:
        exported |= {name for name in module.__all__ if re.fullmatch(r"M(AX|IN)_[A-Z_]+", name)}
    missing = sorted(exported - set(stated))
    assert not missing, f"limits the README does not state: {missing}"


def test_the_limit_reader_reads_every_spelling():
    assert [number(t) for t in ("86400", "1,000,000", "1e300", "2^17", "32 MiB", "0.001")] == [
        86400.0,
        1e6,
        1e300,
        2.0**17,
        32 * 1024**2,
        0.001,
    ]
