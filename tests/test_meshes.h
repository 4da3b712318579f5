// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Tiny meshes built in code for the tests, and paths to the few data files.
#include <specsimp/mesh.h>
#include <specsimp/metrics.h>

#include <string>

namespace specsimp::test {

/// Path of a file in tests/data.
std::string data_path(const std::string& name);

/// Icosphere of the given radius: 12 vertices at level 0, 10*4^level+2 in general
/// (level 4: 2562 vertices).
Mesh icosphere(int level, double radius = 1.0);

/// Regular tetrahedron (closed, 4 vertices).
Mesh tetrahedron();

/// One vertex (index 0) surrounded by `valence` triangles, lying in the z=0 plane:
/// an open disk with one boundary loop.
Mesh vertex_onering(int valence = 6);

/// A closed strip of 7 triangles (i, i+1, i+2) around a circle: a Moebius strip
/// (not orientable).
Mesh moebius_strip();

/// A Klein bottle: an n by n grid of quads (two triangles each) around a torus-like
/// immersion, the last row glued to the first with a flip. Closed, not orientable.
Mesh klein_bottle(int n = 8);

/// An nx by ny grid of unit squares in the z=0 plane, each split into two triangles.
Mesh grid(int nx, int ny);

/// `a` and `b` as one mesh of their components: a's vertices and faces first, then b's
/// moved by `offset` (b's face indices shifted past a's vertices).
Mesh side_by_side(const Mesh& a, const Mesh& b, const Eigen::RowVector3d& offset);

/// Faces of `output` that do not face the `input` surface where they lie
/// (InputSurface::facing <= 0 or NaN: bench/check_output's "flipped").
Index count_folded_faces(const Mesh& input, const Mesh& output);

/// `m` evaluated against itself through the identity projection, k_eval eigenvectors.
SpectralEvaluation self_evaluation(const Mesh& m, int k_eval);

}  // namespace specsimp::test
