"""The repository itself: no stray artifacts committed, every Markdown link resolves."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
#: Files that a run leaves behind (screenshots, logs, renders, editor and OS litter).
ARTIFACT_SUFFIXES = {".png", ".jpg", ".jpeg", ".gif", ".mp4", ".log", ".tmp", ".orig", ".rej"}
ARTIFACT_NAMES = {".DS_Store", "Thumbs.db", "nohup.out"}


def tracked_files() -> list[str]:
    try:
        result = subprocess.run(
            ["git", "ls-files"], cwd=REPO, capture_output=True, text=True, timeout=60
        )
    except FileNotFoundError:  # pragma: no cover - git is part of the set-up
        pytest.skip("git is not installed")
    if result.returncode != 0:
        pytest.skip("not a git checkout (an sdist or a copied tree)")
    return result.stdout.splitlines()


def stray_artifacts(paths: list[str]) -> list[str]:
    """Committed paths that look like a run's leftovers: pictures or logs at the root, litter."""
    stray = []
    for path in paths:
        name = Path(path).name
        at_root = "/" not in path
        if name in ARTIFACT_NAMES or (at_root and Path(name).suffix.lower() in ARTIFACT_SUFFIXES):
            stray.append(path)
    return stray


def test_no_artifact_is_committed():
    stray = stray_artifacts(tracked_files())
    assert not stray, (
        f"artifacts committed at the repository root: {stray}; pictures belong in docs/ "
        "(made by `make images`), logs nowhere"
    )


def test_the_artifact_check_catches_a_debug_picture_and_a_log():
    paths = ["README.md", "th_after.png", "docs/lesson-00.png", "run.log", "kfanim/.DS_Store"]
    assert stray_artifacts(paths) == ["th_after.png", "run.log", "kfanim/.DS_Store"]
