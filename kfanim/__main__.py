"""``python -m kfanim render OUT.gif ...``: the same command line as ``kfanim``."""

import sys


def _run() -> int:
    try:
        from .cli import main
    except KeyboardInterrupt:  # Ctrl-C while the package is still importing
        sys.stderr.write("kfanim: interrupted; nothing was written\n")
        return 130
    return main()


sys.exit(_run())
