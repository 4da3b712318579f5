#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Pictures for ``specsimp compare`` and for parameter studies: the entry point of the
package specsimp_plots/ beside this file (its doc has the contract).

    /usr/bin/python3 specsimp_plots.py DIR
    /usr/bin/python3 specsimp_plots.py --study CSV OUT.png --x COLUMN --y COL[,COL...]
                                       [--logy] [--logx] [--group COLUMN]

Exit status 0; on bad input one line ``specsimp_plots: error: ...`` on stderr and 1.
"""

import os
import sys

# The package directory beside this file wins over this module for the name
# specsimp_plots (a package is found before a module in the same directory).
sys.path.insert(0, os.path.dirname(os.path.realpath(__file__)))
sys.dont_write_bytecode = True     # no __pycache__ in the source or installed tree

from specsimp_plots.cli import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
