# SPDX-License-Identifier: GPL-3.0-or-later
"""Study mode: line plots of columns of a CSV file (one panel per y column, one line
per group), for bench/ and parameter studies. Callable as plot_study(...)."""

import csv
import math
import os

import numpy as np

from .inputs import InputError
from .style import line_colors, pyplot, save


def _number(text, path, line, column):
    text = text.strip()
    if text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise InputError(f"{path}: line {line}: column '{column}': '{text}' is not a "
                         "number")


def plot_study(csv_path, out_png, x, ys, logy=False, logx=False, group=None):
    """Line plots of columns `ys` against column `x` of a CSV file with a header row.

    One panel per y column (shared x axis), one line per value of column `group`."""
    try:
        with open(csv_path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            header = reader.fieldnames or []
            rows = list(reader)
    except OSError as e:
        raise InputError(f"{csv_path}: cannot read: {e.strerror or e}")
    except csv.Error as e:
        raise InputError(f"{csv_path}: bad CSV: {e}")
    for column in [x] + list(ys) + ([group] if group else []):
        if column not in header:
            raise InputError(f"{csv_path}: no column '{column}' (columns: "
                             f"{', '.join(header)})")
    if not rows:
        raise InputError(f"{csv_path}: no data rows")
    series = {}
    for line, row in enumerate(rows, start=2):
        key = (row[group] or "").strip() if group else ""
        point = [_number(row[c] or "", csv_path, line, c) for c in [x] + list(ys)]
        series.setdefault(key, []).append(point)

    plt = pyplot()
    fig, axes = plt.subplots(len(ys), 1, figsize=(9, 3.2 * len(ys) + 1.2),
                             sharex=True, squeeze=False)
    colors = line_colors(len(series))
    for i, (ax, column) in enumerate(zip(axes[:, 0], ys)):
        for (key, points), col in zip(series.items(), colors):
            data = np.array(points)
            data = data[np.argsort(data[:, 0], kind="stable")]
            ok = np.isfinite(data[:, 0]) & np.isfinite(data[:, i + 1])
            if logy:
                ok &= data[:, i + 1] > 0
            ax.plot(data[ok, 0], data[ok, i + 1], "o-", ms=4, color=col,
                    label=f"{group} = {key}" if group else None)
        ax.set_ylabel(column)
        ax.grid(alpha=0.3, which="both")
        if logy:
            ax.set_yscale("log")
        if logx:
            ax.set_xscale("log")
        if group:
            ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel(x)
    axes[0, 0].set_title(os.path.basename(csv_path))
    fig.tight_layout()
    written = []
    save(fig, out_png, written)
    return written
