"""Shared test set-up: a headless matplotlib, seeded hypothesis profiles."""

from __future__ import annotations

import os

import matplotlib
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")
os.environ.setdefault("KFANIM_3D_BACKEND", "image")

# `make test` and CI: the same examples on every clone. Exploratory (`make fuzz`, or
# `pytest --hypothesis-profile=fuzz`): random and many more; what it finds becomes an @example in
# its test, so the derandomized runs keep it.
PROFILES = {"default": (60, True), "ci": (100, True), "fuzz": (2000, False)}
for _name, (_examples, _derandomize) in PROFILES.items():
    settings.register_profile(
        _name,
        max_examples=_examples,
        deadline=None,
        derandomize=_derandomize,
        suppress_health_check=[HealthCheck.too_slow],
    )
settings.load_profile(
    os.environ.get("KFANIM_HYPOTHESIS_PROFILE") or ("ci" if os.environ.get("CI") else "default")
)


def pytest_terminal_summary(terminalreporter):
    """Say loudly, at the very end, when browser tests did not run (a silent skip hides them)."""
    skipped = [
        report
        for report in terminalreporter.stats.get("skipped", [])
        if "tests/browser/" in report.nodeid.replace("\\", "/")
    ]
    if not skipped:
        return
    reasons = sorted({str(report.longrepr[-1]) for report in skipped if report.longrepr})
    terminalreporter.write_sep("!", f"BROWSER TESTS SKIPPED: {len(skipped)} did not run", red=True)
    for reason in reasons:
        terminalreporter.write_line(f"  reason: {reason}")
    terminalreporter.write_line(
        "  install what they drive (as root): apt-get update && "
        "DEBIAN_FRONTEND=noninteractive apt-get install -y chromium libatomic1"
    )
