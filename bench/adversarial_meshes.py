#!/usr/bin/env python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Valid but adversarial meshes for the timing cases of issue 12 item 7.

  fan      a disk: one centre vertex joined to a ring of N vertices, with R - 1 more
           rings of N vertices around it (R = 1: the plain fan, every triangle at the
           centre); the outer ring is the boundary.
  bicone   two apexes joined to one ring of N vertices (closed, genus 0).

usage: bench/adversarial_meshes.py fan|bicone OUT.obj [--valence N] [--rings R]
"""
import argparse
import math


def fan(n, rings):
    verts = [(0.0, 0.0, 0.0)]
    for r in range(1, rings + 1):
        radius = r / rings
        # Stagger alternate rings by half a step so the quads split into fair triangles.
        shift = 0.5 * (r % 2)
        for i in range(n):
            t = 2 * math.pi * (i + shift) / n
            verts.append((radius * math.cos(t), radius * math.sin(t), 0.0))
    ring = lambda r, i: 1 + (r - 1) * n + i % n
    faces = [(0, ring(1, i), ring(1, i + 1)) for i in range(n)]
    for r in range(1, rings):
        for i in range(n):
            a, b = ring(r, i), ring(r, i + 1)
            c, d = ring(r + 1, i), ring(r + 1, i + 1)
            if r % 2:  # inner ring shifted back: its vertex i sits between outer i and i+1
                faces += [(a, d, b), (a, c, d)]
            else:
                faces += [(a, c, b), (b, c, d)]
    return verts, faces


def bicone(n):
    verts = [(0.0, 0.0, 1.0), (0.0, 0.0, -1.0)]
    for i in range(n):
        t = 2 * math.pi * i / n
        verts.append((math.cos(t), math.sin(t), 0.0))
    ring = lambda i: 2 + i % n
    faces = []
    for i in range(n):
        faces.append((0, ring(i), ring(i + 1)))
        faces.append((1, ring(i + 1), ring(i)))
    return verts, faces


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("kind", choices=["fan", "bicone"])
    ap.add_argument("out")
    ap.add_argument("--valence", type=int, default=5000)
    ap.add_argument("--rings", type=int, default=1)
    a = ap.parse_args()
    verts, faces = fan(a.valence, a.rings) if a.kind == "fan" else bicone(a.valence)
    with open(a.out, "w") as f:
        for v in verts:
            f.write("v %.17g %.17g %.17g\n" % v)
        for t in faces:
            f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


if __name__ == "__main__":
    main()
