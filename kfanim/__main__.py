"""``python -m kfanim render OUT.gif ...``: the same command line as ``kfanim``."""

import sys

from .cli import main

sys.exit(main())
