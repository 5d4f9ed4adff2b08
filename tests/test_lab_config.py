"""JupyterLab's page config for the lessons: no busy favicon (jupyter-config/labconfig).

JupyterLab's ``faviconbusy`` plugin swaps the page's icon when the kernel goes busy and back
when it goes idle. The kernel goes busy and idle for every message a widget sends it, so while a
slider is dragged the page swapped its icon ~50 times a second, each swap a DOM change and an
icon fetch on the page's main thread. Measured in JupyterLab in Chromium on 2 cores (lesson 02's
time slider, 3 s drags, 4 alternating pairs): 16.6-18.9 pictures per second with the busy
favicon, 21.1-26.3 without. The status bar still shows the kernel's state.

Here: the config file holds exactly that, the plugin it names is one this JupyterLab has, this
environment's JupyterLab reads it, and ``make`` and ``binder/postBuild`` install it (an
editable install skips data-files). tests/browser/test_lab_sliders.py checks in the browser
that a drag no longer changes the icon.
"""

from __future__ import annotations

import json
import os
import subprocess
import tomllib
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SOURCE = "jupyter-config/labconfig/page_config.d/kfanim.json"
INSTALLED = "etc/jupyter/labconfig/page_config.d/kfanim.json"
SERVER_SOURCE = "jupyter-config/jupyter_server_config.d/kfanim.json"
PLUGIN = "@jupyterlab/application-extension:faviconbusy"


def test_the_page_config_turns_off_only_the_busy_favicon():
    config = json.loads((REPO / SOURCE).read_text())
    assert config == {"disabledExtensions": {PLUGIN: True}}


def test_the_plugin_it_turns_off_is_one_of_this_jupyterlabs():
    """A renamed plugin would leave the config turning off nothing."""
    commands = pytest.importorskip("jupyterlab.commands")
    static = Path(commands.get_app_dir()) / "static"
    bundles = list(static.glob("*.js"))
    assert bundles, static
    assert any(f'"{PLUGIN}"'.encode() in path.read_bytes() for path in bundles)


def test_this_environments_jupyterlab_reads_it():
    """As JupyterLab builds the page: every config level, the package's file among them."""
    config = pytest.importorskip("jupyterlab_server.config")
    from jupyter_core.paths import jupyter_path

    page = config.get_page_config([os.path.join(p, "labextensions") for p in jupyter_path()])
    assert PLUGIN in page["disabledExtensions"]


def test_the_package_make_and_binder_install_both_configs(tmp_path):
    data_files = tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"][
        "data-files"
    ]
    assert data_files["etc/jupyter/labconfig/page_config.d"] == [SOURCE]
    makefile = (REPO / "Makefile").read_text()
    assert f"install -D -m 644 {SOURCE}" in makefile
    assert f"$(VENV)/{INSTALLED}" in makefile
    # binder/postBuild run as repo2docker runs it, with a python that only reports its prefix
    prefix, bin_dir = tmp_path / "env", tmp_path / "bin"
    bin_dir.mkdir()
    fake = bin_dir / "python"
    fake.write_text(
        '#!/bin/bash\nif [ "$1" = "-c" ]; then echo "' + str(prefix) + '"; fi\nexit 0\n'
    )
    fake.chmod(0o755)
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}"}
    done = subprocess.run(
        ["bash", str(REPO / "binder" / "postBuild")],
        cwd=REPO, env=env, capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert (prefix / INSTALLED).read_text() == (REPO / SOURCE).read_text()
    server = prefix / "etc/jupyter/jupyter_server_config.d/kfanim.json"
    assert server.read_text() == (REPO / SERVER_SOURCE).read_text()
