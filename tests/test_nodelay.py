"""kfanim.nodelay: the Jupyter server's websockets send each message at once (TCP_NODELAY).

Measured in JupyterLab in Chromium (python -m benchmarks --only browser shows the effect): with
Nagle's algorithm on, a frame the kernel sent reached the page a median 31 ms later; with it
off, 5 ms. These tests check the mechanism on a real tornado websocket and that the
environment's Jupyter servers load the extension.
"""

from __future__ import annotations

import asyncio
import json
import subprocess
import sys
import threading
from pathlib import Path

import pytest

tornado = pytest.importorskip("tornado")

from tornado import httpserver, netutil, web, websocket  # noqa: E402

from kfanim import nodelay  # noqa: E402

REPO = Path(__file__).resolve().parents[1]


def _server_socket_nodelay() -> tuple[bool, bool]:
    """Open a websocket to a tornado server in this process; (server side, client side)."""
    seen = {}

    class Echo(websocket.WebSocketHandler):
        def on_message(self, message):
            seen["server"] = nodelay.nodelay_of(self.ws_connection.stream.socket)
            self.write_message(message)

    async def run():
        sockets = netutil.bind_sockets(0, "127.0.0.1")  # non-blocking, as tornado wants
        port = sockets[0].getsockname()[1]
        server = httpserver.HTTPServer(web.Application([("/ws", Echo)]))
        server.add_sockets(sockets)
        client = await websocket.websocket_connect(f"ws://127.0.0.1:{port}/ws")
        await client.write_message("hello")
        assert await client.read_message() == "hello"
        seen["client"] = nodelay.nodelay_of(client.protocol.stream.socket)
        client.close()
        server.stop()

    # in a thread of its own: this process may already run an event loop (Playwright's)
    failure: list[BaseException] = []

    def in_thread():
        try:
            asyncio.run(run())
        except BaseException as error:  # noqa: BLE001 - reported below
            failure.append(error)

    thread = threading.Thread(target=in_thread)
    thread.start()
    thread.join(60)
    if failure:
        raise failure[0]
    return seen["server"], seen["client"]


def test_tornado_leaves_nagle_on_by_default_which_is_what_the_extension_changes():
    """In a fresh interpreter (this process may have enabled it already)."""
    code = (
        "import sys; sys.path.insert(0, {!r}); import test_nodelay as t; "
        "print(t._server_socket_nodelay())"
    ).format(str(REPO / "tests"))
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            timeout=60, cwd=REPO)  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "(False, False)"


def test_enable_turns_nagle_off_for_every_websocket_and_is_idempotent():
    nodelay.enable()
    nodelay.enable()
    assert nodelay.enabled()
    assert _server_socket_nodelay() == (True, True)


def test_the_environments_jupyter_servers_load_the_extension():
    """`make` puts jupyter-config/.../kfanim.json into the environment (binder/postBuild too)."""
    config = json.loads(
        (REPO / "jupyter-config" / "jupyter_server_config.d" / "kfanim.json").read_text()
    )
    assert config == {"ServerApp": {"jpserver_extensions": {"kfanim.nodelay": True}}}
    listed = subprocess.run(
        [sys.executable, "-m", "jupyter_server", "extension", "list"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    text = listed.stdout + listed.stderr
    assert "kfanim.nodelay" in text and "enabled" in text.split("kfanim.nodelay", 1)[1][:40], text
    post_build = (REPO / "binder" / "postBuild").read_text()
    assert "jupyter-config/jupyter_server_config.d/kfanim.json" in post_build
    makefile = (REPO / "Makefile").read_text()
    assert "jupyter-config/jupyter_server_config.d/kfanim.json" in makefile
    assert "-m kfanim.nodelay voila" in makefile  # stand-alone Voila loads no extensions


def test_the_launcher_needs_a_module_and_runs_it_with_nagle_off(tmp_path):
    with pytest.raises(SystemExit, match="usage"):
        nodelay.main([])
    script = tmp_path / "probe_module.py"
    script.write_text(
        "from kfanim import nodelay\nimport sys\nprint(nodelay.enabled(), sys.argv[1:])\n"
    )
    result = subprocess.run(
        [sys.executable, "-m", "kfanim.nodelay", "probe_module", "--flag"],
        capture_output=True, text=True, timeout=60, cwd=tmp_path,
        env={**__import__("os").environ, "PYTHONPATH": str(tmp_path)},
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "True ['--flag']"
