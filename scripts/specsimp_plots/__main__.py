"""python3 -m specsimp_plots (with scripts/ on the path): the same as specsimp_plots.py."""

import sys

from .cli import main

sys.exit(main())
