// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the fast engine: the partition's tracked eigenbasis (Ritz values and
// vectors), carried through the collapses between exact eigensolves.
#include <specsimp/mesh.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <atomic>
#include <utility>
#include <vector>

#include "parallel.h"
#include "star.h"

namespace specsimp::detail {

/// Relative gap below which consecutive eigenvalues are treated as one eigenspace...
inline constexpr double kClusterGap = 1e-3;
/// ...relative to the larger of the pair, or to this fraction of the largest eigenvalue
/// when that is smaller (the zero eigenvalues of a partition's components).
inline constexpr double kClusterGapFloor = 1e-12;
/// A commit's k x k problem is solved by first-order perturbation theory when every
/// rotation it gives is at most this (solve_rayleigh_ritz()).
inline constexpr double kFirstOrderRotation = 1e-3;
/// From this k on, the k x k work of a commit is split (RitzBasis::set_parallel()):
/// below, a part is a few microseconds, about what handing it to a helper costs.
inline constexpr Eigen::Index kParallelK = 48;
/// The accumulated rotation is applied to the stored rows after at least this many
/// commits (more in larger partitions: #slots / k)...
inline constexpr int kMinFlushInterval = 32;

/// Ritz values lambda (ascending) and Ritz vectors phi Y, one row per partition slot.
/// phi is not rotated at every commit, which would cost O(#slots k^2): the k x k Y
/// accumulates the rotations and is applied to phi every flush interval. Rows of phi Y
/// are cached until the basis changes (a commit touches O(1) rows but rotates all).
class RitzBasis {
 public:
  /// No basis (k = 0) over `slots` rows.
  void clear(Eigen::Index slots);
  /// The exact eigenpairs of the partition: `values` and, per slot s, row local[s] of
  /// `vectors` (a zero row where local[s] < 0, a vertex outside the submesh).
  void reset(const Eigen::VectorXd& values, const Eigen::MatrixXd& vectors,
             const std::vector<int>& local);

  /// Where the k x k work of a commit runs (solve_rayleigh_ritz(), rotate() and
  /// StarEstimator::commit_system(); serial_for() unless set): their parts are split
  /// the same way on any threads, so the results do not depend on them.
  void set_parallel(ParallelFor parallel) { parallel_ = std::move(parallel); }
  /// The loop for a commit's k x k parts: set_parallel()'s from k = kParallelK on,
  /// serial_for() below.
  const ParallelFor& parallel() const { return k() >= kParallelK ? parallel_ : serial_; }

  Eigen::Index k() const { return lambda_.size(); }
  const Eigen::VectorXd& lambda() const { return lambda_; }
  /// (first index, size) of each group of repeated eigenvalues (kClusterGap).
  const std::vector<std::pair<int, int>>& clusters() const { return clusters_; }

  /// The Ritz vector entries at slot s, computed on first use after the basis changed
  /// (one row of phi Y, k^2 multiply-adds) and cached. While set_concurrent() is on,
  /// threads may call it at once: the first to ask for a row computes it, the others
  /// wait for it. A row is the same whichever thread computes it.
  Eigen::Ref<const Eigen::RowVectorXd> ritz(int s) const;
  /// While set (parallel estimates), ritz() takes each row it computes by an atomic
  /// claim; the basis itself must not change meanwhile.
  void set_concurrent(bool concurrent) { concurrent_ = concurrent; }

  /// The collapse of slot sv into su at alpha: row su becomes (1 - alpha) row su +
  /// alpha row sv, row sv zero (the restriction Q Phi).
  void merge_rows(int su, int sv, double alpha);
  /// The eigenpairs of a commit's k x k problem Af y = l Bf y, near (diag(lambda), I):
  /// first-order perturbation theory,
  ///   y_j = e_j (1 - dB_jj / 2) + sum_i e_i (A_ij - l_j B_ij) / (l_j - l_i),
  ///   l_j' = A_jj - l_j dB_jj,
  /// when every rotation z_ij it gives is at most kFirstOrderRotation (B-orthonormal and
  /// Ritz to first order, errors O(z^2) until the next refresh: cheaper than the dense
  /// solve, with L_evd and ||C|| about the same; bench/results). Where some
  /// rotations are larger (close eigenvalues, larger changes), the basis vectors they
  /// couple form groups: each group's block is solved exactly, and first-order theory
  /// runs in the basis those blocks rotate to (solve_near_diagonal()); a dense k x k
  /// solve only when that fails. (A large k, as in the global stage, has close
  /// eigenvalues at almost every commit: without the groups it would take the dense
  /// solve there.) False when that fails too (the basis broke down).
  bool solve_rayleigh_ritz(const Eigen::MatrixXd& Af, const Eigen::MatrixXd& Bf,
                           Eigen::VectorXd& values, Eigen::MatrixXd& vectors) const;
  /// After merge_rows(): the basis becomes [phi Y, E] [Yc; -W Yc] with Ritz values
  /// `values`, E the hat functions of the slots `hat_slots` (W has one row per slot,
  /// none without a local correction).
  void rotate(const Eigen::VectorXd& values, const Eigen::MatrixXd& Yc, const Eigen::MatrixXd& W,
              const std::vector<int>& hat_slots);

 private:
  /// solve_rayleigh_ritz() on the symmetric parts A, B: first-order theory where the
  /// rotations are small, the exact solve on each group of basis vectors coupled by a
  /// rotation above kFirstOrderRotation. False when it does not apply.
  bool solve_near_diagonal(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                           Eigen::VectorXd& values, Eigen::MatrixXd& vectors) const;
  /// First-order rotations of one column j: z_i = (a_i - l b_i) / (l - ell_i), i < k
  /// (a, b column j of A, B; l = ell_j; z_j is not a rotation).
  static void rotations_column(const double* a, const double* b, double l, const double* ell,
                               double* z, Eigen::Index k);
  void basis_changed();
  /// Applies the accumulated rotation to the stored rows.
  void flush();
  /// Groups of consecutive eigenvalues closer than kClusterGap (one eigenspace).
  void update_clusters();

  ParallelFor parallel_ = serial_for;
  ParallelFor serial_ = serial_for;
  RowMatrix phi_;
  Eigen::MatrixXd Y_;  ///< k x k accumulated Rayleigh-Ritz rotation
  int since_flush_ = 0;
  int flush_every_ = kMinFlushInterval;
  /// A row's stamp while a thread computes it (epoch_ never reaches it).
  static constexpr unsigned kComputing = ~0u;
  /// ritz()'s row of slot s into the cache, stamped with epoch_ (release).
  void compute_row(int s) const;
  mutable RowMatrix cache_;  ///< ritz() rows, valid where stamp == epoch_
  mutable std::vector<std::atomic<unsigned>> cache_stamp_;
  unsigned epoch_ = 1;
  bool concurrent_ = false;
  Eigen::VectorXd lambda_;
  std::vector<std::pair<int, int>> clusters_;
  // solve_near_diagonal()'s work space: union-find parents, (group, index) pairs, the
  // rotated problem, its diagonal and the coupled groups.
  mutable std::vector<Eigen::Index> group_, roots_;
  mutable std::vector<std::pair<Eigen::Index, Eigen::Index>> members_;
  mutable Eigen::MatrixXd rotated_A_, rotated_B_;
  mutable Eigen::VectorXd ell_;
  mutable std::vector<Eigen::VectorXi> groups_;  ///< the coupled groups (2 or more)
  /// Per group: its block's eigenpairs (the rotation Y_G).
  mutable std::vector<Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>> block_solvers_;
  Eigen::MatrixXd Y_next_;  ///< rotate()'s product
};

}  // namespace specsimp::detail
