"""Binder: repo2docker reads binder/ and writes a Dockerfile that sets up the whole environment.

``repo2docker --no-build --debug`` prints the Dockerfile it would build (no Docker needed); the
test checks that it installs binder/environment.yml, the Debian packages of binder/apt.txt
(headless VTK) and runs binder/postBuild (which installs kfanim itself).
"""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
BINDER = REPO / "binder"


@pytest.fixture(scope="module")
def repo2docker_output() -> str:
    """What ``repo2docker --no-build --debug`` prints: its log and the Dockerfile."""
    if importlib.util.find_spec("repo2docker") is None:
        if os.environ.get("CI"):
            pytest.fail("repo2docker is not installed (it is in the test extra: make test)")
        pytest.skip("repo2docker is not installed (pip install -e '.[test]')")
    command = [sys.executable, "-m", "repo2docker", "--no-build", "--debug"]
    command += ["--user-id", "1000", "--user-name", "jovyan", str(REPO)]
    result = subprocess.run(command, capture_output=True, text=True, timeout=120)
    output = result.stdout + result.stderr
    assert result.returncode == 0, output
    return output


@pytest.fixture(scope="module")
def dockerfile(repo2docker_output) -> str:
    start = repo2docker_output.find("\nFROM ")
    assert start >= 0, f"no Dockerfile in the repo2docker output:\n{repo2docker_output}"
    end = repo2docker_output.find("\nCMD ", start)
    return repo2docker_output[start : end if end >= 0 else None]


def test_dockerfile_builds_the_conda_environment_of_binder(dockerfile):
    assert "COPY --chown=1000:1000 src/binder/environment.yml" in dockerfile
    assert re.search(
        r'env update -p \$\{NB_PYTHON_PREFIX\} --file "binder/environment.yml"', dockerfile
    )


def test_dockerfile_installs_the_debian_packages_of_apt_txt(dockerfile):
    packages = BINDER.joinpath("apt.txt").read_text().split()
    assert {"libegl1", "libgl1-mesa-dri"} <= set(packages)
    install = re.search(r"apt-get install --yes --no-install-recommends ([^&\\]+)", dockerfile)
    assert install, "the Dockerfile installs no apt.txt packages"
    assert install.group(1).split() == packages


def test_dockerfile_runs_post_build_which_installs_kfanim(dockerfile):
    assert "RUN ./binder/postBuild" in dockerfile
    post_build = BINDER.joinpath("postBuild")
    assert os.access(post_build, os.X_OK)
    assert re.search(r"pip install --no-deps -e \.$", post_build.read_text(), re.MULTILINE)


def test_binder_python_is_the_one_repo2docker_builds(repo2docker_output):
    pinned = re.search(r"python=(\d+\.\d+)", BINDER.joinpath("environment.yml").read_text())
    assert pinned
    assert f"Building conda environment for python={pinned.group(1)}" in repo2docker_output
