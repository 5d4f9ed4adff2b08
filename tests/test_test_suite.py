"""The test suite itself: deterministic by default, loud about browser tests it did not run."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

from hypothesis import settings

REPO = Path(__file__).resolve().parents[1]


def test_the_loaded_hypothesis_profile_is_derandomized():
    """`make test` and CI must give the same examples on every fresh clone."""
    if os.environ.get("KFANIM_HYPOTHESIS_PROFILE") == "fuzz":
        return  # the exploratory profile is random on purpose
    assert settings().derandomize is True
    assert settings.get_profile("ci").derandomize is True
    assert settings.get_profile("default").derandomize is True
    assert settings.get_profile("fuzz").derandomize is False


def run_pytest(tmp_path: Path, body: str) -> subprocess.CompletedProcess:
    """Run pytest on a copy of our tests/conftest.py plus one browser test with ``body``."""
    tests = tmp_path / "tests"
    (tests / "browser").mkdir(parents=True)
    shutil.copy(REPO / "tests" / "conftest.py", tests / "conftest.py")
    (tests / "browser" / "test_page.py").write_text(
        f"import pytest\n\n\ndef test_page():\n    {body}\n"
    )
    env = {key: value for key, value in os.environ.items() if key != "CI"}
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-q", "tests"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
    )


def test_skipped_browser_tests_are_announced_in_the_summary(tmp_path):
    result = run_pytest(tmp_path, 'pytest.skip("chromium is not installed")')
    assert result.returncode == 0, result.stdout + result.stderr
    assert "BROWSER TESTS SKIPPED: 1 did not run" in result.stdout
    assert "chromium is not installed" in result.stdout
    assert "apt-get install -y chromium libatomic1" in result.stdout


def test_no_announcement_when_browser_tests_ran(tmp_path):
    result = run_pytest(tmp_path, "assert True")
    assert result.returncode == 0, result.stdout + result.stderr
    assert "BROWSER TESTS SKIPPED" not in result.stdout


def test_make_test_installs_or_names_the_browser_packages():
    """`make test` depends on the target that installs chromium (as root) or prints the command."""
    dry = subprocess.run(
        ["make", "-n", "test"], cwd=REPO, capture_output=True, text=True, timeout=60
    ).stdout
    assert "chromium libatomic1" in dry
    assert "apt-get install -y" in dry
    makefile = (REPO / "Makefile").read_text()
    assert "Without them the browser tests are SKIPPED" in makefile
    assert "--hypothesis-profile=fuzz" in makefile
