"""Low-latency websockets for the Jupyter server that shows the lessons (TCP_NODELAY).

Jupyter Server relays every kernel message to the page over a tornado websocket, and tornado
leaves Nagle's algorithm on for websockets unless an application turns it off. A burst of
messages (a slider's echo, then a new picture) then waits for the browser's delayed
acknowledgement before the rest is written: measured in JupyterLab in Chromium, a frame the
kernel sent took a median 31 ms to reach the page; with TCP_NODELAY it took 5 ms, and a slider
step went from 60 ms to 33 ms to the new picture. Interactive widgets want every message at
once, so this turns Nagle's algorithm off for every websocket of the server process.

Use it as

- a Jupyter server extension (JupyterLab, Notebook, JupyterHub's single-user servers, Voila
  inside JupyterLab): ``jupyter server extension enable --sys-prefix kfanim.nodelay``, which
  ``make`` and ``binder/postBuild`` run;
- a launcher for servers that load no extensions (stand-alone Voila): ``python -m
  kfanim.nodelay voila notebooks/studio.ipynb ...`` runs that command's module with it on.

It only sets a socket option; nothing else about the server changes. Standard library and
tornado only (tornado is imported when ``enable()`` runs, in the server process).
"""

from __future__ import annotations

import runpy
import socket
import sys

__all__ = ["enable", "enabled"]

_PATCHED = "_kfanim_nodelay"


def enable() -> None:
    """Turn Nagle's algorithm off for every websocket connection this process accepts or opens
    from now on (idempotent)."""
    from tornado import websocket

    protocol = websocket.WebSocketProtocol13
    if getattr(protocol, _PATCHED, False):
        return
    receive = protocol._receive_frame_loop

    async def _receive_frame_loop(self):
        # The connection is established and has its stream: the one place every websocket
        # of both sides (server handlers and clients) passes through first.
        try:
            self.stream.set_nodelay(True)
        except (AttributeError, OSError):  # a closed stream or a socket without the option
            pass
        return await receive(self)

    protocol._receive_frame_loop = _receive_frame_loop
    setattr(protocol, _PATCHED, True)


def enabled() -> bool:
    """True when ``enable()`` has run in this process."""
    from tornado import websocket

    return bool(getattr(websocket.WebSocketProtocol13, _PATCHED, False))


def nodelay_of(sock: socket.socket) -> bool:
    """Whether a TCP socket has Nagle's algorithm turned off (for tests and diagnostics)."""
    return bool(sock.getsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY))


# -- Jupyter server extension ------------------------------------------------------------------
def _jupyter_server_extension_points() -> list[dict]:
    return [{"module": "kfanim.nodelay"}]


def _load_jupyter_server_extension(serverapp) -> None:
    enable()
    serverapp.log.info("kfanim.nodelay: websockets send at once (TCP_NODELAY)")


# -- launcher ----------------------------------------------------------------------------------
def main(argv: list[str] | None = None) -> None:
    """``python -m kfanim.nodelay MODULE [ARGS...]``: run ``python -m MODULE ARGS`` with
    ``enable()`` in effect."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0].startswith("-"):
        raise SystemExit("usage: python -m kfanim.nodelay MODULE [ARGS...]  (e.g. voila app.ipynb)")
    enable()
    module, sys.argv = argv[0], argv
    runpy.run_module(module, run_name="__main__", alter_sys=True)


if __name__ == "__main__":  # pragma: no cover - exercised by the browser tests' Voila server
    main()
