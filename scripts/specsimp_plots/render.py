# SPDX-License-Identifier: GPL-3.0-or-later
"""A software renderer for the HKS pictures: an orthographic camera and a numpy
z-buffer rasteriser, flat Lambert shading, per-pixel interpolated colour field.
Knows numpy only (the colour map is passed in)."""

import math
from dataclasses import dataclass

import numpy as np

RENDER_SIZE = 800             # render width = height, pixels
RENDER_SUPERSAMPLE = 2        # rasterise at this multiple, then average (antialiasing)
RENDER_MARGIN = 0.05          # free border around the bounding sphere, fraction
AMBIENT = 0.3                 # shade = AMBIENT + (1 - AMBIENT) |n . light|
LIGHT_DIR = (-0.35, 0.45, 1.0)  # view space: x right, y up, z toward the viewer

@dataclass
class Camera:
    """Orthographic camera: world point p -> view p @ rotation.T - offset."""
    rotation: np.ndarray       # rows: view x (right), y (up), z (toward viewer)
    offset: np.ndarray         # view coordinates of the image centre (z = 0)
    half_extent: float         # view distance from the image centre to the frame
    size: int                  # image width = height, pixels (before supersampling)


def make_camera(vertices, view, size=RENDER_SIZE):
    """A camera looking from the view angles, framing the projection of the bounding
    box of `vertices` (its 8 corners) centred in the square image."""
    # Canonical coordinates q_j = p_perm[j] (a cyclic permutation, so a rotation) put
    # the chosen up axis in the role of y.
    perm = {"x": [2, 0, 1], "y": [0, 1, 2], "z": [1, 2, 0]}[view["up"]]
    az, el = math.radians(view["azimuth"]), math.radians(view["elevation"])
    toward = np.array([math.sin(az) * math.cos(el), math.sin(el),
                       math.cos(az) * math.cos(el)])
    right = np.cross([0.0, 1.0, 0.0], toward)
    right /= np.linalg.norm(right)
    up = np.cross(toward, right)
    rot = np.zeros((3, 3))
    rot[:, perm] = np.stack([right, up, toward])   # columns reordered to world axes
    lo, hi = vertices.min(axis=0), vertices.max(axis=0)
    corners = np.array([[hi[i] if (c >> i) & 1 else lo[i] for i in range(3)]
                        for c in range(8)]) @ rot.T
    c_lo, c_hi = corners.min(axis=0), corners.max(axis=0)
    offset = np.array([0.5 * (c_lo[0] + c_hi[0]), 0.5 * (c_lo[1] + c_hi[1]), 0.0])
    half = max(0.5 * float(np.max((c_hi - c_lo)[:2])), 1e-12)
    return Camera(rotation=rot, offset=offset, half_extent=half, size=size)


def project(camera, points, scale_factor=1):
    """World points -> (pixel x, pixel y, depth) at `scale_factor` x the image size.

    Pixel (0, 0) is the top left corner; larger depth is closer to the viewer."""
    n = camera.size * scale_factor
    view = points @ camera.rotation.T - camera.offset
    scale = 0.5 * n * (1.0 - 2.0 * RENDER_MARGIN) / camera.half_extent
    return 0.5 * n + view[:, 0] * scale, 0.5 * n - view[:, 1] * scale, view[:, 2]


def rasterize(sx, sy, sz, faces, n, max_candidates=1 << 20, strip=64):
    """Z-buffer rasterisation of triangles in an n x n image (pixel centres at +0.5).

    Returns (tri, b1, b2, depth), flat arrays of n*n pixels: the nearest triangle
    (-1 where none), barycentric weights of its 2nd and 3rd corner, and the depth.
    Vectorised: every triangle's bounding box is cut into strips of at most `strip`
    rows; the strips are grouped by power-of-two box size and scanned in chunks of
    at most `max_candidates` candidate pixels. Ties go to the lower triangle index.
    """
    x, y, z = sx[faces], sy[faces], sz[faces]                      # (m, 3) each
    det = (y[:, 1] - y[:, 2]) * (x[:, 0] - x[:, 2]) \
        + (x[:, 2] - x[:, 1]) * (y[:, 0] - y[:, 2])
    x0 = np.maximum(np.ceil(x.min(axis=1) - 0.5), 0).astype(np.int64)
    x1 = np.minimum(np.floor(x.max(axis=1) - 0.5), n - 1).astype(np.int64)
    y0 = np.maximum(np.ceil(y.min(axis=1) - 0.5), 0).astype(np.int64)
    y1 = np.minimum(np.floor(y.max(axis=1) - 0.5), n - 1).astype(np.int64)
    tri = np.flatnonzero((np.abs(det) > 1e-12) & (x1 >= x0) & (y1 >= y0))
    # Split tall boxes into strips of at most `strip` rows.
    heights = y1[tri] - y0[tri] + 1
    pieces = (heights + strip - 1) // strip
    tri = np.repeat(tri, pieces)
    first = np.cumsum(pieces) - pieces
    piece = np.arange(len(tri)) - np.repeat(first, pieces)
    sy0 = y0[tri] + piece * strip
    sh = np.minimum(y1[tri] - sy0 + 1, strip)
    sw = x1[tri] - x0[tri] + 1
    # Group by box size rounded up to powers of two.
    ew = np.ceil(np.log2(sw)).astype(np.int64)
    eh = np.ceil(np.log2(sh)).astype(np.int64)
    group = ew * 64 + eh
    order = np.argsort(group, kind="stable")
    bounds = np.flatnonzero(np.diff(group[order])) + 1
    inv_det = 1.0 / det

    zbuf = np.full(n * n, -np.inf)
    tri_buf = np.full(n * n, -1, dtype=np.int64)
    b1_buf = np.zeros(n * n)
    b2_buf = np.zeros(n * n)
    for sel in np.split(order, bounds):
        if len(sel) == 0:
            continue
        bw, bh = 1 << int(ew[sel[0]]), 1 << int(eh[sel[0]])
        ox = np.tile(np.arange(bw), bh)
        oy = np.repeat(np.arange(bh), bw)
        chunk = max(1, max_candidates // (bw * bh))
        for c in range(0, len(sel), chunk):
            s = sel[c:c + chunk]
            t = tri[s]
            px_i = x0[t][:, None] + ox
            py_i = sy0[s][:, None] + oy
            valid = (ox < sw[s][:, None]) & (oy < sh[s][:, None])
            px, py = px_i + 0.5, py_i + 0.5
            dx, dy = px - x[t, 2][:, None], py - y[t, 2][:, None]
            l0 = ((y[t, 1] - y[t, 2])[:, None] * dx
                  + (x[t, 2] - x[t, 1])[:, None] * dy) * inv_det[t][:, None]
            l1 = ((y[t, 2] - y[t, 0])[:, None] * dx
                  + (x[t, 0] - x[t, 2])[:, None] * dy) * inv_det[t][:, None]
            l2 = 1.0 - l0 - l1
            eps = -1e-9
            inside = valid & (l0 >= eps) & (l1 >= eps) & (l2 >= eps)
            r, k = np.nonzero(inside)
            if len(r) == 0:
                continue
            l1v, l2v = l1[r, k], l2[r, k]
            tv = t[r]
            depth = (1.0 - l1v - l2v) * z[tv, 0] + l1v * z[tv, 1] + l2v * z[tv, 2]
            pix = py_i[r, k] * n + px_i[r, k]
            # Nearest fragment per pixel within the chunk, then against the buffer.
            o = np.lexsort((tv, -depth, pix))
            keep = np.ones(len(o), dtype=bool)
            keep[1:] = pix[o[1:]] != pix[o[:-1]]
            o = o[keep]
            p = pix[o]
            win = depth[o] > zbuf[p]
            o, p = o[win], p[win]
            zbuf[p], tri_buf[p] = depth[o], tv[o]
            b1_buf[p], b2_buf[p] = l1v[o], l2v[o]
    return tri_buf, b1_buf, b2_buf, zbuf


@dataclass
class Render:
    """A shaded image (size x size x 3, floats in 0..1, white background)."""
    image: np.ndarray
    marker: tuple = None        # (x, y, visible) of the marked vertex, in pixels


def render_mesh(vertices, faces, colors01, camera, cmap, mark_vertex=None,
                supersample=RENDER_SUPERSAMPLE):
    """Renders a mesh coloured by per-vertex scalars in 0..1 (interpolated per pixel,
    mapped by `cmap`), flat Lambert shaded (two-sided) with one directional light."""
    n = camera.size * supersample
    sx, sy, sz = project(camera, vertices, supersample)
    tri, b1, b2, zbuf = rasterize(sx, sy, sz, faces, n)
    covered = tri >= 0
    rgb = np.ones((n * n, 3))
    t = tri[covered]
    f = faces[t]
    value = (1.0 - b1[covered] - b2[covered]) * colors01[f[:, 0]] \
        + b1[covered] * colors01[f[:, 1]] + b2[covered] * colors01[f[:, 2]]
    normals = face_normals(vertices, faces) @ camera.rotation.T
    light = np.asarray(LIGHT_DIR) / np.linalg.norm(LIGHT_DIR)
    shade = AMBIENT + (1.0 - AMBIENT) * np.abs(normals[t] @ light)
    rgb[covered] = cmap(np.clip(value, 0.0, 1.0))[:, :3] * shade[:, None]
    # Average supersample x supersample blocks (antialiasing on the white background).
    s = supersample
    image = rgb.reshape(camera.size, s, camera.size, s, 3).mean(axis=(1, 3))
    marker = None
    if mark_vertex is not None:
        mx, my, mz = sx[mark_vertex], sy[mark_vertex], sz[mark_vertex]
        ix, iy = int(np.clip(mx, 0, n - 1)), int(np.clip(my, 0, n - 1))
        visible = mz >= zbuf[iy * n + ix] - 1e-2 * camera.half_extent
        marker = (mx / s - 0.5, my / s - 0.5, bool(visible))
    return Render(image=image, marker=marker)


def face_normals(vertices, faces):
    """Unit face normals (zero for degenerate faces)."""
    v = vertices[faces]
    nrm = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    length = np.linalg.norm(nrm, axis=1, keepdims=True)
    return np.divide(nrm, length, out=np.zeros_like(nrm), where=length > 0)
