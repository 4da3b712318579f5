# SPDX-License-Identifier: GPL-3.0-or-later
"""What the compare figures and the study plots share: matplotlib on the Agg backend,
the resolution, saving, the line colours and the panel grid."""

DPI = 100


def pyplot():
    """matplotlib.pyplot on the Agg backend (imported only once input is checked)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(fig, path, written):
    """Writes `fig` to `path` as PNG, closes it and appends the path to `written`."""
    fig.savefig(path, dpi=DPI)
    pyplot().close(fig)
    written.append(path)


def line_colors(count):
    """`count` distinct line colours (tab10, repeating)."""
    cmap = pyplot().get_cmap("tab10")
    return [cmap(i % 10) for i in range(count)]


def grid(count, max_cols=3):
    """(rows, columns) of a panel grid for `count` panels."""
    cols = min(count, max_cols)
    return (count + cols - 1) // cols, cols
