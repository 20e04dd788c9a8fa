"""``python -m brushdesign``: the same command line as the ``brushdesign`` script."""

import sys

from brushdesign.cli import main

sys.exit(main())
