// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file projection.h
/// Fine-to-coarse projection matrices P (#coarse by #fine, rows summing to 1) for meshes
/// made elsewhere, and their check. The P of specsimp's own collapses is tracked by
/// ProjectionTracker (edit_mesh.h, beside the collapse record it applies).

#include <specsimp/edit_mesh.h>
#include <specsimp/mesh.h>

#include <Eigen/SparseCore>

namespace specsimp {

/// Closest-point projection for a coarse mesh made without a tracked P (another tool):
/// row i holds the barycentric coordinates, on the fine triangle containing it, of the
/// point of the fine surface closest to coarse vertex i (at most 3 nonzeros, sum 1).
/// Uses CGAL's AABB tree; O((#fine + #coarse) log #fine).
/// @param fine           the fine mesh (#fine vertices)
/// @param coarse_points  #coarse by 3 positions (usually the coarse mesh's V)
/// @return P             #coarse by #fine, row-stochastic
Eigen::SparseMatrix<double> closest_point_projection(const Mesh& fine,
                                                     const MatrixX3d& coarse_points);

/// Throws InputError unless P is a projection from `fine` to `coarse` vertices: #coarse
/// by #fine, finite, no entry below -1e-12, every row summing to 1 within 1e-9 (each
/// coarse vertex an affine, in practice convex, combination of fine vertices). The message
/// names the first offending row or entry.
void check_projection(const Eigen::SparseMatrix<double>& P, Index coarse, Index fine);

}  // namespace specsimp
