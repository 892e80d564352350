"""``python -m fowtfd.cli ARGS``: the same as ``fowtfd ARGS``."""

import sys

from .main import main

sys.exit(main())
