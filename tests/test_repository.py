"""The repository itself: no stray artifacts committed, every Markdown link resolves."""

from __future__ import annotations

import json
import re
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


# -- Markdown links ------------------------------------------------------------------------------
LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)|!\[[^\]]*\]\(([^)\s]+)\)")
HTML_LINK = re.compile(r"""<(?:a|img)\s[^>]*(?:href|src)=["']([^"']+)["']""", re.I)


def markdown_texts() -> list[tuple[Path, str]]:
    """(file, Markdown text) for README, CONTRIBUTING, docs/*.md and every notebook's Markdown."""
    texts = [(path, path.read_text(encoding="utf-8")) for path in REPO.glob("*.md")]
    texts += [(path, path.read_text(encoding="utf-8")) for path in (REPO / "docs").glob("*.md")]
    for notebook in sorted((REPO / "notebooks").glob("*.ipynb")):
        cells = json.loads(notebook.read_text(encoding="utf-8"))["cells"]
        text = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
        texts.append((notebook, text))
    return texts


NOT_LINKS = re.compile(r"```.*?```|\$\$.*?\$\$|\$[^$\n]+\$|`[^`\n]+`", re.S)


def local_targets(text: str) -> list[str]:
    """Link targets that point into the repository (not web addresses, mail or page anchors).

    Code and math are no Markdown: ``[P_0, P_1](u)`` inside ``$...$`` is a formula.
    """
    text = NOT_LINKS.sub("", text)
    targets = [a or b for a, b in LINK.findall(text)] + HTML_LINK.findall(text)
    return [
        target
        for target in targets
        if not re.match(r"[a-z][a-z0-9+.-]*:", target, re.I) and not target.startswith("#")
    ]


def broken_links(source: Path, text: str) -> list[str]:
    broken = []
    for target in local_targets(text):
        path = target.split("#")[0].split("?")[0]
        if path and not (source.parent / path).exists():
            broken.append(target)
    return broken


def test_every_markdown_link_resolves():
    found = {
        str(source.relative_to(REPO)): broken
        for source, text in markdown_texts()
        if (broken := broken_links(source, text))
    }
    assert not found, f"links to files that do not exist: {found}"
    assert sum(len(local_targets(text)) for _, text in markdown_texts()) > 20  # links were read


def test_the_link_check_finds_a_missing_file(tmp_path):
    (tmp_path / "there.md").write_text("x")
    text = (
        "[a](there.md) [b](missing.md#part) ![c](gone.png) [w](https://example.org) [d](#top) "
        "$[P_0, P_1](u)$ `[x](y)`"
    )
    assert broken_links(tmp_path / "README.md", text) == ["missing.md#part", "gone.png"]
