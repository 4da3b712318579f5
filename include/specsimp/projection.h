#pragma once
/// @file projection.h
/// Fine-to-coarse projection matrices P (#coarse by #fine, rows summing to 1).

#include <specsimp/edit_mesh.h>
#include <specsimp/mesh.h>

#include <Eigen/SparseCore>
#include <utility>
#include <vector>

namespace specsimp {

/// Tracks P = Q_n ... Q_1 (Eq. 4.5) through a sequence of collapses.
/// Stored as one sparse row per (fine-indexed) vertex: a collapse (u <- v, alpha) sets
/// row_u = (1-alpha) row_u + alpha row_v (Eq. 4.3 for alpha = 1/2) and drops row_v.
/// Rows of different vertices are independent, so collapses in separate regions may be
/// applied concurrently.
class ProjectionTracker {
 public:
  explicit ProjectionTracker(Index num_fine_vertices);

  /// Applies the restriction Q of one collapse.
  void apply(const CollapseRecord& record);

  /// Current row of vertex v as (fine index, weight) pairs, sorted by index.
  const std::vector<std::pair<Index, double>>& row(Index v) const { return rows_[v]; }

  /// Assembles P for the compacted coarse mesh.
  /// @param old_to_new  from EditMesh::to_mesh: kernel vertex -> coarse vertex or -1
  /// @return #coarse by #fine sparse matrix, rows summing to 1
  Eigen::SparseMatrix<double> matrix(const std::vector<Index>& old_to_new) const;

 private:
  std::vector<std::vector<std::pair<Index, double>>> rows_;
};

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
