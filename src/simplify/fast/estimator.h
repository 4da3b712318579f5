// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the fast engine: the estimators of a trial collapse (u <- v, alpha) in the
// partition's Ritz basis, reading the mesh only (so candidates are estimated in
// parallel, one Scratch per thread):
//  - first order: lambda_i' ~ lambda_i + dA_ii - lambda_i dB_ii, dA and dB the change of
//    the projected matrices, sums over the star's edges and vertices (O(k) per edge),
//    plus a one-vertex Schur step at the merged vertex (the screening estimate);
//    inside a cluster of repeated eigenvalues, in the basis that diagonalises the
//    perturbation;
//  - the local correction: one Schur-complement step per eigenvalue over the hat
//    functions of the merged vertex and its ring (correct());
//  - the commit's enriched k x k Rayleigh-Ritz problem (commit_system()).
#include <specsimp/edit_mesh.h>

#include <Eigen/Core>
#include <array>
#include <vector>

#include "ritz_basis.h"
#include "star.h"

namespace specsimp::detail {

/// correct(): below l m <= this x d (l the eigenvalue, m the largest lumped mass and d
/// the smallest stiffness on S) one factorization of D serves every eigenvalue through
/// (D - l M)^-1 ~ D^-1 + l D^-1 M D^-1, error O((l m / d)^2); above, (D - l M)^-1 itself.
inline constexpr double kLowFrequencyRatio = 0.1;
/// Scratch matrices with a column per star vertex or rim edge start at this many
/// columns and only grow.
inline constexpr Eigen::Index kMinScratchColumns = 32;

class StarEstimator {
 public:
  StarEstimator(const EditMesh& mesh, const PieceView& view, const RitzBasis& basis)
      : mesh_(mesh), view_(view), basis_(basis) {}

  /// For a collapse (u, v, alpha) that leaves a high-valence end where it is (alpha 0
  /// keeps u's position and Ritz row, 1 keeps v's) while the other end has an ordinary
  /// valence: that other end. Only the faces around it change, so the star's terms
  /// (differences after - before) may be summed over them alone, in O(its valence)
  /// instead of O(the high valence). -1 otherwise.
  Index changed_end(Index u, Index v, double alpha) const;

  /// Faces of the partition around u and v (each once): u's, then those of v without
  /// u (an alive face with u is in u's list). With only >= 0 (u or v, changed_end()):
  /// the faces around it.
  void star_faces(Index u, Index v, std::vector<Index>& out, Index only = -1) const;

  /// Adds the change of the projected matrices, (Q Phi)^T L' (Q Phi) - Phi^T L Phi and
  /// the same for M, restricted to the basis vectors [start, start + len), to A and B
  /// (len x len), from the star's terms (prepare_star(), collapsed_star()):
  /// sum over edges of w (x_a - x_b)(x_a - x_b)^T and over vertices of m x x^T, the
  /// edges and masses after the collapse minus those before.
  /// Terms::Stiffness adds to A alone, Terms::Mass to B alone (the same sums as Both).
  enum class Terms { Both, Stiffness, Mass };
  static void add_terms(const Scratch& sc, Eigen::Index start, Eigen::Index len, Eigen::MatrixXd& A,
                        Eigen::MatrixXd& B, Terms terms = Terms::Both);

  /// The partition faces around u and v (each once) as local vertex ids, the star's
  /// edge weights and masses before the collapse, and (with diagonal) the terms of the
  /// first-order estimates that every placement shares. only: see star_faces() (the
  /// placements must then be those of changed_end()).
  void prepare_star(Index u, Index v, Scratch& sc, bool diagonal, Index only = -1) const;

  /// The star after collapsing (u, v) at alpha (prepare_star first): the merged row,
  /// the weights of its spokes and of the rim, and the masses.
  void collapsed_star(Index u, Index v, double alpha, Scratch& sc) const;

  /// First-order estimate of the eigenvalues after collapsing (u, v) at alpha
  /// (prepare_star first): lambda_i' ~ lambda_i + dA_ii - lambda_i dB_ii in the basis
  /// that diagonalises the perturbation inside each cluster.
  void first_order(Index u, Index v, double alpha, Scratch& sc, FirstOrder& out) const;

  /// Adds one triangle of the collapsed neighbourhood (corner positions x) to the
  /// local system: lumped masses, L'_SS and the rows of L' X on S.
  void add_local_triangle(const LocalTriangle& tri, const std::array<const Eigen::Vector3d*, 3>& x,
                          Scratch& sc, LocalSystem& ls) const;

  /// Builds the LocalSystem of the collapse (u <- v, alpha) without touching the mesh.
  /// S leaves out high-valence ring vertices: their hat functions would bring in all
  /// their faces (a smaller enrichment, the same kind of correction).
  /// The topology and the terms of the triangles away from the merged vertex do not
  /// depend on alpha: they are kept in sc (sc.base) for the other placements of (u, v).
  void assemble_local(Index u, Index v, double alpha, Scratch& sc, LocalSystem& ls) const;

  /// Corrects first-order estimates with the local enrichment: per eigenvalue, one
  /// Schur-complement step over the hat functions of S,
  ///   lambda_i <- (a_ii - c^T (D - l M_SS)^-1 c) / b_ii, c = (L' - l M') x_i on S,
  /// D = L'_SS. For the low frequencies (l M_SS small against D, kLowFrequencyRatio) one
  /// factorization of D serves every l through (D - l M)^-1 ~ D^-1 + l D^-1 M D^-1; the
  /// higher ones share one eigendecomposition of the pencil (D, M_SS) (pencil_of()). An
  /// eigenvalue at or above the pencil's smallest (D - l M_SS not positive definite), or
  /// with a vertex of S without mass, keeps its first-order estimate. Columns are in the
  /// basis of first_order() (its rotations inside clusters).
  void correct(Index u, Index v, double alpha, FirstOrder& fo, Scratch& sc) const;
  /// correct()'s pencil: sc.pencil the eigenpairs of M^-1/2 D M^-1/2 (D = ls.D, M = ls.m)
  /// and sc.Y = Q^T M^-1/2 sc.C; false when a mass is not positive or the solver fails.
  static bool pencil_of(const LocalSystem& ls, Scratch& sc);

  /// The k x k problem of committing (u <- v, alpha): Af = A, Bf = B, the projected
  /// matrices of the restricted basis Q Phi (add_terms()), enriched (with
  /// local_correction, when L'_SS is positive definite) by one local correction per
  /// eigenvector at its own eigenvalue (the directions of correct()),
  ///   x_i + E z_i, z_i = -(D - l_i M_SS)^-1 (L' - l_i M') x_i on S (first order in l_i),
  /// E the hat functions of S: the problem in the basis T = [I; Z] of [Q Phi, E], which
  /// matches the (k + |S|)-dimensional one closely at a fraction of its cost.
  /// W = -Z (|S| x k; empty without the enrichment); S is sc.local.S. Its independent
  /// parts run through RitzBasis::parallel().
  void commit_system(Index u, Index v, double alpha, bool local_correction, Scratch& sc,
                     Eigen::MatrixXd& Af, Eigen::MatrixXd& Bf, Eigen::MatrixXd& W) const;

 private:
  const EditMesh& mesh_;
  PieceView view_;
  const RitzBasis& basis_;
};

}  // namespace specsimp::detail
