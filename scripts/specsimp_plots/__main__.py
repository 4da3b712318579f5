# SPDX-License-Identifier: GPL-3.0-or-later
"""python3 -m specsimp_plots (scripts/ on the path): the same as specsimp_plots.py."""

import sys

from .cli import main

sys.exit(main())
