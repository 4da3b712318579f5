# SPDX-License-Identifier: GPL-3.0-or-later
"""Pictures for ``specsimp compare`` and for parameter studies (the package behind
scripts/specsimp_plots.py).

Usage
-----
    /usr/bin/python3 specsimp_plots.py DIR
    /usr/bin/python3 specsimp_plots.py --study CSV OUT.png --x COLUMN --y COL[,COL...]
                                       [--logy] [--logx] [--group COLUMN]

Needs only the standard library, numpy, scipy and matplotlib (Debian packages
python3-numpy, python3-scipy, python3-matplotlib). Draws with the Agg backend.
Exit status 0 on success; on bad input one line ``specsimp_plots: error: ...`` on
stderr and exit status 1 (set SPECSIMP_PLOTS_DEBUG=1 to get a traceback instead).

Modules
-------
  inputs    compare.json and the files it names, read and checked (InputError)
  render    camera and z-buffer rasteriser for the HKS renders (numpy only)
  figures   the compare pictures
  study     the --study line plots
  style     matplotlib (Agg), resolution, line colours, shared by figures and study
  cli       the command line (argument checks, one-line errors, exit status)

Compare mode: input (DIR/compare.json, every path relative to DIR)
------------------------------------------------------------------
    {
      "input": {"name": "bunny", "mesh": "input.off", "vertices": 3485,
                "eigenvalues": [k floats, ascending, first ~0],
                "hks": "input_hks.txt"},
      "hks": {"t": 0.01, "reference_vertex": 123},
      "k_eval": 100,
      "methods": [
        {"name": "qem", "mesh": "qem/mesh.off", "vertices": 600,
         "eigenvalues": [k floats],
         "C": {"own": "qem/C_own.mtx", "closest": "qem/C_closest.mtx"},
         "hks": "qem/hks.txt"},
        ...
      ],
      "view": {"azimuth": -25, "elevation": 15, "up": "y"}      (optional)
    }

Every key shown is required except "C"/"own" and "view". Checks made before any
picture is drawn (each failure is a bad-input error):
  * meshes are ASCII OFF (comments after '#', blank lines allowed; polygons with
    more than 3 corners are fan-triangulated); "vertices" equals the file's count;
  * hks files hold one finite float per vertex of their mesh;
  * C files are Matrix Market (array or coordinate), 2-D, finite; their shape is
    normally k_eval x k_eval but any shape is drawn as it is;
  * eigenvalue lists are non-empty lists of numbers (null is read as NaN, which
    is not drawn); only the first k_eval are drawn;
  * method names match [A-Za-z0-9_.+-]+, are unique, and are not "input" or
    "all" (they become file names); reference_vertex indexes the input mesh.
"view" (angles in degrees, up axis x|y|z) sets the camera of the HKS renders;
default azimuth -25, elevation 15, up y: looking from +z (the up axis vertical),
turned 25 degrees about the up axis and raised 15 degrees.

Compare mode: output (PNG, into DIR)
------------------------------------
  fmap_<method>_<own|closest>.png  C as a heat map (bwr, fixed limits -1..1:
                                   red positive, blue negative; arrows on the
                                   colour bar when some |C| > 1), rows = output
                                   eigenfunctions, columns = input eigenfunctions.
  fmap_all.png                     one panel per method (closest P), shared scale.
  eigenvalues.png                  first k_eval eigenvalues, input in black.
  eigenvalue_errors.png            |l_out - l_in| / l_in per index, log y; indices
                                   where l_in <= 1e-8 max(l_in) (index 0) skipped.
  hks_<input|method>.png           render of the mesh coloured by HKS, Lambert
                                   shaded, same camera for all (framing the
                                   projected bounding box of the input); the
                                   input render marks the reference vertex with
                                   a red star (hollow if hidden from the camera).
  hks_all.png                      all renders side by side, one colour bar.
The HKS colour scale is the input's: [min, max] of the input's values, on a log
scale (LogNorm) when max / (smallest positive value, floored at 1e-6 max) > 100,
values outside clipped to the ends. Colormap viridis. `specsimp compare` itself
writes the meshes coloured by this rule, hks_<input|method>.ply, with the library's
PLY writer (apps/hks_colors.h; plots_test checks that the two agree).

Study mode
----------
Line plots from a CSV file with a header row: one panel per --y column (stacked,
shared x axis), one line per distinct value of --group (if given), points sorted
by x. Empty cells are skipped; other non-numeric cells in the plotted columns are
bad input. Also callable as plot_study(...) from other scripts.
"""

from .cli import PROG, main
from .figures import draw_compare
from .inputs import InputError, load_compare, read_off
from .study import plot_study

__all__ = ["PROG", "InputError", "draw_compare", "load_compare", "main", "plot_study",
           "read_off"]
