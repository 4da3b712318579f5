# SPDX-License-Identifier: GPL-3.0-or-later
"""The pictures of `specsimp compare`: functional maps, eigenvalues and their errors,
the heat kernel signature renders (file names in the package's doc)."""

import os
import time

import numpy as np

from .inputs import load_compare
from .render import RENDER_SIZE, make_camera, render_mesh
from .style import grid, line_colors, pyplot, save

FMAP_CMAP = "bwr"
FMAP_VMAX = 1.0               # symmetric fixed limits, comparable across methods
HKS_CMAP = "viridis"
HKS_LOG_RANGE = 100.0         # use a log colour scale above this max/min ratio
HKS_LOG_FLOOR = 1e-6          # smallest value of a log scale, relative to the max
ZERO_EIGENVALUE = 1e-8        # eigenvalues below this times the max are "zero"


def _fmap_axes(ax, c, title):
    """Draws C on `ax`; returns the image (for a colour bar)."""
    im = ax.imshow(c, cmap=FMAP_CMAP, vmin=-FMAP_VMAX, vmax=FMAP_VMAX,
                   interpolation="nearest", origin="upper")
    ax.set_title(title)
    ax.set_xlabel("input eigenfunction")
    ax.set_ylabel("output eigenfunction")
    return im


def _fmap_extend(matrices):
    big = max(float(np.max(np.abs(c))) for c in matrices) > FMAP_VMAX
    return "both" if big else "neither"


def plot_fmaps(cmp, out_dir, written):
    """fmap_<method>_<kind>.png for every available C, and fmap_all.png (closest P)."""
    plt = pyplot()
    for m in cmp.methods:
        for kind, c in m.fmaps.items():
            fig, ax = plt.subplots(figsize=(9, 8))
            im = _fmap_axes(ax, c, f"Functional map C: {m.label}, {kind} P\n"
                            f"{c.shape[0]} x {c.shape[1]}, max |C| = "
                            f"{np.max(np.abs(c)):.3g}")
            fig.colorbar(im, ax=ax, extend=_fmap_extend([c]), label="C entry")
            fig.tight_layout()
            save(fig, os.path.join(out_dir, f"fmap_{m.key}_{kind}.png"), written)
    if not cmp.methods:
        return
    rows, cols = grid(len(cmp.methods))
    fig, axes = plt.subplots(rows, cols, figsize=(4.4 * cols + 1.2, 4.2 * rows),
                             squeeze=False)
    for ax in axes.flat[len(cmp.methods):]:
        ax.set_visible(False)
    for ax, m in zip(axes.flat, cmp.methods):
        im = _fmap_axes(ax, m.fmaps["closest"], m.label)
    fig.suptitle(f"Functional maps C (closest-point P), input {cmp.input.label}")
    fig.tight_layout(rect=(0, 0, 0.92, 1))
    cax = fig.add_axes((0.93, 0.15, 0.015, 0.7))
    fig.colorbar(im, cax=cax, extend=_fmap_extend(m.fmaps["closest"]
                                                  for m in cmp.methods))
    save(fig, os.path.join(out_dir, "fmap_all.png"), written)


def plot_eigenvalues(cmp, out_dir, written):
    """eigenvalues.png and eigenvalue_errors.png."""
    plt = pyplot()
    k = cmp.k_eval
    ref = cmp.input.eigenvalues[:k]
    colors = line_colors(len(cmp.methods))

    fig, ax = plt.subplots(figsize=(10, 7))
    ax.plot(np.arange(len(ref)), ref, "k.-", lw=1.5, ms=5, label=cmp.input.label,
            zorder=3)
    for m, col in zip(cmp.methods, colors):
        ev = m.eigenvalues[:k]
        ax.plot(np.arange(len(ev)), ev, ".-", color=col, lw=1, ms=4, label=m.label)
    ax.set_xlabel("eigenvalue index (0 = constant eigenfunction)")
    ax.set_ylabel("eigenvalue (unit-area normalised)")
    ax.set_title(f"First {k} Laplace-Beltrami eigenvalues: input vs outputs")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    save(fig, os.path.join(out_dir, "eigenvalues.png"), written)

    fig, ax = plt.subplots(figsize=(10, 7))
    finite_ref = np.where(np.isfinite(ref), ref, 0.0)
    nonzero = finite_ref > ZERO_EIGENVALUE * max(float(np.max(finite_ref)), 0.0)
    drawn = False
    for m, col in zip(cmp.methods, colors):
        n = min(len(ref), len(m.eigenvalues))
        idx = np.flatnonzero(nonzero[:n])
        err = np.abs(m.eigenvalues[idx] - ref[idx]) / ref[idx]
        ok = np.isfinite(err) & (err > 0)          # zero error cannot be drawn on log y
        if np.any(ok):
            drawn = True
        ax.plot(idx[ok], err[ok], ".-", color=col, lw=1, ms=4, label=m.label)
    if drawn:
        ax.set_yscale("log")
    ax.set_xlabel("eigenvalue index")
    ax.set_ylabel("relative error |λ_out − λ_in| / λ_in")
    ax.set_title(f"Eigenvalue relative error against {cmp.input.label} "
                 "(zero eigenvalues skipped)")
    ax.grid(alpha=0.3, which="both")
    if cmp.methods:
        ax.legend()
    fig.tight_layout()
    save(fig, os.path.join(out_dir, "eigenvalue_errors.png"), written)


def hks_norm(values):
    """The shared HKS colour scale from the input's values (see the package doc).
    compare's hks_*.ply use the same rule in C++ (apps/hks_colors.cpp): change both;
    plots_test compares them."""
    from matplotlib.colors import LogNorm, Normalize
    vmax = float(np.max(values))
    vmin = float(np.min(values))
    positive = values[values > 0]
    if vmax > 0 and len(positive):
        log_min = max(float(np.min(positive)), HKS_LOG_FLOOR * vmax)
        if vmax / log_min > HKS_LOG_RANGE:
            return LogNorm(vmin=log_min, vmax=vmax, clip=True)
    if vmax <= vmin:
        vmin, vmax = vmin - 0.5, vmax + 0.5
    return Normalize(vmin=vmin, vmax=vmax, clip=True)


def hks01(norm, values):
    """HKS values mapped to 0..1 by the shared scale (masked values -> 0)."""
    return np.clip(np.ma.filled(norm(values), 0.0), 0.0, 1.0).astype(np.float64)


def _hks_colorbar(fig, norm, cmap, t, **kwargs):
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import LogNorm
    scale = "log scale" if isinstance(norm, LogNorm) else "linear scale"
    sm = ScalarMappable(norm=norm, cmap=cmap)
    return fig.colorbar(sm, label=f"HKS k_t(ref, x), t = {t:g} ({scale})", **kwargs)


def _show_render(ax, render, title):
    """Shows a render; a marked vertex is a red star (hollow when hidden)."""
    ax.imshow(render.image, interpolation="antialiased")
    ax.set_axis_off()
    ax.set_autoscale_on(False)       # a marker outside the frame must not move it
    if render.marker is not None:
        mx, my, visible = render.marker
        ax.plot([mx], [my], marker="*", ms=16, mfc="red" if visible else "none",
                mec="white" if visible else "red", mew=1.5, ls="none")
        title += "\n(red star: reference vertex" + ("" if visible else ", hidden") + ")"
    ax.set_title(title)


def plot_hks(cmp, out_dir, written, timings=None, render_size=RENDER_SIZE):
    """hks_<key>.png per shape and hks_all.png; renders of
    `render_size` pixels square. `timings` (a list) receives (key, faces, seconds)
    per render."""
    plt = pyplot()
    cmap = plt.get_cmap(HKS_CMAP)
    norm = hks_norm(cmp.input.hks)
    camera = make_camera(cmp.input.vertices, cmp.view, render_size)
    shapes = [cmp.input] + cmp.methods
    renders = []
    for shape in shapes:
        colors01 = hks01(norm, shape.hks)
        start = time.perf_counter()
        mark = cmp.reference_vertex if shape is cmp.input else None
        render = render_mesh(shape.vertices, shape.faces, colors01, camera, cmap, mark)
        if timings is not None:
            timings.append((shape.key, len(shape.faces), time.perf_counter() - start))
        renders.append(render)
        fig = plt.figure(figsize=(10, 8.6))
        ax = fig.add_axes((0.02, 0.02, 0.78, 0.9))
        _show_render(ax, render, f"Heat kernel signature: {shape.label}")
        cax = fig.add_axes((0.84, 0.1, 0.03, 0.75))
        _hks_colorbar(fig, norm, cmap, cmp.hks_t, cax=cax)
        save(fig, os.path.join(out_dir, f"hks_{shape.key}.png"), written)

    rows, cols = grid(len(shapes))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols + 1.3, 4.4 * rows),
                             squeeze=False)
    for ax in axes.flat[len(shapes):]:
        ax.set_visible(False)
    for ax, shape, render in zip(axes.flat, shapes, renders):
        _show_render(ax, render, shape.label)
    fig.suptitle(f"Heat kernel signature, t = {cmp.hks_t:g}, reference vertex "
                 f"{cmp.reference_vertex} of the input; shared colour scale")
    fig.tight_layout(rect=(0, 0, 0.9, 1))
    cax = fig.add_axes((0.91, 0.15, 0.015, 0.7))
    _hks_colorbar(fig, norm, cmap, cmp.hks_t, cax=cax)
    save(fig, os.path.join(out_dir, "hks_all.png"), written)


def draw_compare(root, timings=None, render_size=RENDER_SIZE):
    """Checks DIR/compare.json and writes every picture; returns the files written."""
    cmp = load_compare(root)
    written = []
    plot_fmaps(cmp, root, written)
    plot_eigenvalues(cmp, root, written)
    plot_hks(cmp, root, written, timings, render_size)
    return written
