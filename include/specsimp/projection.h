// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file projection.h
/// Fine-to-coarse projection matrices P (#coarse by #fine, rows summing to 1) for meshes
/// made elsewhere, and their check. The P of specsimp's own collapses is tracked by
/// ProjectionTracker (edit_mesh.h, beside the collapse record it applies).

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

/// The prolongation of a multigrid hierarchy from `coarse` to `fine` (a hierarchy's
/// level and the level before it, simplify_hierarchy()): #fine by #coarse, row j the
/// barycentric coordinates of the point of the coarse surface closest to fine vertex j,
/// that is closest_point_projection(coarse, fine.V). It interpolates functions on the
/// coarse mesh, exactly those linear on its triangles. (HierarchyLevel::P_step's
/// transpose is no such interpolation: a fine vertex's row there holds only the coarse
/// vertex it was merged into, and none when the collapse that removed it placed the
/// merged vertex at an end.)
Eigen::SparseMatrix<double> prolongation(const Mesh& coarse, const Mesh& fine);

/// Throws InputError unless P is a projection from `fine` to `coarse` vertices: #coarse
/// by #fine, finite, no entry below -1e-12, every row summing to 1 within 1e-9 (each
/// coarse vertex an affine, in practice convex, combination of fine vertices). The message
/// names the first offending row or entry.
void check_projection(const Eigen::SparseMatrix<double>& P, Index coarse, Index fine);

/// How far check_projection_fits() lets P carry the fine vertices from the coarse ones:
/// the root mean square of the distances, in root-mean-square edge lengths of the coarse
/// mesh.
inline constexpr double kProjectionFitTolerance = 1.0;

/// Throws InputError unless P (already through check_projection()) belongs to these two
/// meshes: carried by P, the fine vertices must land near the coarse ones (root mean
/// square of |(P V_fine)_i - V_coarse_i| at most kProjectionFitTolerance coarse edge
/// lengths). specsimp's own P carries them exactly onto the coarse vertices (QEM's, which
/// places vertices elsewhere, within half an edge), a closest-point P onto the fine
/// surface beside them; the P of another numbering or another mesh of the same size lands
/// several edge lengths away. The message names the coarse vertex farthest off.
void check_projection_fits(const Eigen::SparseMatrix<double>& P, const Mesh& fine,
                           const Mesh& coarse);

}  // namespace specsimp
