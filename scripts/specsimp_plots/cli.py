# SPDX-License-Identifier: GPL-3.0-or-later
"""The command line: DIR (compare mode) or --study CSV OUT.png; exit status 0, or 1 with
one line `specsimp_plots: error: ...` on stderr (SPECSIMP_PLOTS_DEBUG=1: a traceback
for unexpected errors instead)."""

import argparse
import os
import sys

from .figures import draw_compare
from .inputs import InputError
from .study import plot_study

PROG = "specsimp_plots"


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors and exit status 1."""

    def error(self, message):
        raise InputError(message)


def _parse_args(argv):
    p = _Parser(prog="specsimp_plots.py",
                description="Pictures for 'specsimp compare' (DIR) or a parameter "
                            "study (--study CSV OUT.png).")
    p.add_argument("dir", nargs="?", help="compare output directory with compare.json")
    p.add_argument("--study", nargs=2, metavar=("CSV", "OUT_PNG"),
                   help="line plots from a CSV file instead")
    p.add_argument("--x", help="study: x column")
    p.add_argument("--y", help="study: y column(s), comma separated")
    p.add_argument("--group", help="study: one line per distinct value of this column")
    p.add_argument("--logy", action="store_true", help="study: log y axes")
    p.add_argument("--logx", action="store_true", help="study: log x axis")
    p.add_argument("--timings", action="store_true",
                   help="compare: print the time of every HKS render")
    args = p.parse_args(argv)
    if args.study:
        if args.dir is not None:
            raise InputError("give either DIR or --study, not both")
        if not args.x or not args.y:
            raise InputError("--study needs --x and --y")
        args.y = [c for c in args.y.split(",") if c]
        if not args.y:
            raise InputError("--y needs at least one column")
    elif args.dir is None:
        raise InputError("missing DIR (or --study CSV OUT.png)")
    return args


def main(argv=None):
    """Command-line entry point; returns the exit status."""
    try:
        args = _parse_args(sys.argv[1:] if argv is None else argv)
        if args.study:
            written = plot_study(args.study[0], args.study[1], args.x, args.y,
                                 logy=args.logy, logx=args.logx, group=args.group)
        else:
            timings = [] if args.timings else None
            written = draw_compare(args.dir, timings)
            for key, faces, seconds in timings or []:
                print(f"{PROG}: render hks_{key}: {faces} faces, {seconds:.2f} s")
        print(f"{PROG}: wrote {len(written)} files")
        return 0
    except InputError as e:
        msg = str(e).replace("\n", " ")
        print(f"{PROG}: error: {msg}", file=sys.stderr)
        return 1
    except Exception as e:      # anything else is reported the same way
        if os.environ.get("SPECSIMP_PLOTS_DEBUG"):
            raise
        msg = f"{type(e).__name__}: {e}".replace("\n", " ")
        print(f"{PROG}: error: {msg}", file=sys.stderr)
        return 1
