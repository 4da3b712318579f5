// SPDX-License-Identifier: GPL-3.0-or-later
// The fast engine's tracked eigenbasis (ritz_basis.h).
#include "ritz_basis.h"

#include <specsimp/errors.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "spin_team.h"

namespace specsimp::detail {

void RitzBasis::clear(Eigen::Index slots) {
  phi_ = RowMatrix::Zero(slots, 0);
  Y_.resize(0, 0);
  basis_changed();
  lambda_.resize(0);
  clusters_.clear();
}

void RitzBasis::reset(const Eigen::VectorXd& values, const Eigen::MatrixXd& vectors,
                      const std::vector<int>& local) {
  const Eigen::Index k = values.size();
  lambda_ = values;
  update_clusters();
  phi_ = RowMatrix::Zero(static_cast<Eigen::Index>(local.size()), k);
  for (size_t i = 0; i < local.size(); ++i)
    if (local[i] >= 0) phi_.row(static_cast<Eigen::Index>(i)) = vectors.row(local[i]);
  Y_ = Eigen::MatrixXd::Identity(k, k);
  since_flush_ = 0;
  basis_changed();
  flush_every_ = std::max<int>(
      kMinFlushInterval, static_cast<int>(local.size()) / std::max<int>(1, static_cast<int>(k)));
}

Eigen::Ref<const Eigen::RowVectorXd> RitzBasis::ritz(int s) const {
  std::atomic<unsigned>& stamp = cache_stamp_[static_cast<size_t>(s)];
  unsigned seen = stamp.load(std::memory_order_acquire);
  if (seen == epoch_) return cache_.row(s);
  // Concurrently, the row is claimed first; a thread that loses the claim waits for the
  // winner's row (a gemv of k^2, under a microsecond at the defaults).
  if (!concurrent_ || (seen != kComputing && stamp.compare_exchange_strong(
                                                 seen, kComputing, std::memory_order_acquire))) {
    compute_row(s);
    return cache_.row(s);
  }
  for (int turn = 0; stamp.load(std::memory_order_acquire) != epoch_; ++turn) wait_turn(turn);
  return cache_.row(s);
}

void RitzBasis::compute_row(int s) const {
  cache_.row(s).noalias() = phi_.row(s) * Y_;
  cache_stamp_[static_cast<size_t>(s)].store(epoch_, std::memory_order_release);
}

void RitzBasis::basis_changed() {
  ++epoch_;
  if (epoch_ == kComputing) {  // wrapped: restamp every row as old
    epoch_ = 1;
    for (auto& stamp : cache_stamp_) stamp.store(0, std::memory_order_relaxed);
  }
  if (cache_.rows() != phi_.rows() || cache_.cols() != phi_.cols()) {
    cache_.resize(phi_.rows(), phi_.cols());
    cache_stamp_ = std::vector<std::atomic<unsigned>>(static_cast<size_t>(phi_.rows()));
    for (auto& stamp : cache_stamp_) stamp.store(epoch_ - 1, std::memory_order_relaxed);
  }
}

void RitzBasis::flush() {
  phi_ = (phi_ * Y_).eval();
  Y_ = Eigen::MatrixXd::Identity(Y_.rows(), Y_.cols());
  since_flush_ = 0;
  basis_changed();
}

void RitzBasis::update_clusters() {
  clusters_.clear();
  const Eigen::Index k = lambda_.size();
  for (Eigen::Index i = 0; i < k;) {
    Eigen::Index j = i;
    while (j + 1 < k && std::abs(lambda_[j + 1] - lambda_[j]) <=
                            kClusterGap * std::max(std::abs(lambda_[j + 1]),
                                                   kClusterGapFloor * std::abs(lambda_[k - 1])))
      ++j;
    if (j > i) clusters_.emplace_back(static_cast<int>(i), static_cast<int>(j - i + 1));
    i = j + 1;
  }
}

void RitzBasis::merge_rows(int su, int sv, double alpha) {
  phi_.row(su) = (1.0 - alpha) * phi_.row(su) + alpha * phi_.row(sv);
  phi_.row(sv).setZero();
  basis_changed();
}

bool RitzBasis::solve_rayleigh_ritz(const Eigen::MatrixXd& Af, const Eigen::MatrixXd& Bf,
                                    Eigen::VectorXd& values, Eigen::MatrixXd& vectors) const {
  const Eigen::Index k = lambda_.size();
  const Eigen::MatrixXd A = 0.5 * (Af + Af.transpose()), B = 0.5 * (Bf + Bf.transpose());
  if (solve_near_diagonal(A, B, values, vectors)) return true;
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> rr(A, B);
  if (rr.info() != Eigen::Success || !rr.eigenvalues().allFinite()) return false;
  values = rr.eigenvalues().head(k);
  vectors = rr.eigenvectors();
  return true;
}

void RitzBasis::rotations_column(const double* a, const double* b, double l, const double* ell,
                                 double* z, Eigen::Index k) {
  for (Eigen::Index i = 0; i < k; ++i) z[i] = (a[i] - l * b[i]) / (l - ell[i]);
}

bool RitzBasis::solve_near_diagonal(const Eigen::MatrixXd& A_in, const Eigen::MatrixXd& B_in,
                                    Eigen::VectorXd& values, Eigen::MatrixXd& vectors) const {
  const Eigen::Index k = lambda_.size();
  // Basis vectors i, j are coupled when the first-order rotation z_ij is large.
  group_.resize(k);
  std::iota(group_.begin(), group_.end(), 0);
  const auto root = [&](Eigen::Index i) {
    while (group_[i] != i) i = group_[i] = group_[group_[i]];
    return i;
  };
  // The rotations are kept in `vectors`: without a coupled pair they are the answer.
  vectors.resize(k, k);
  values.resize(k);
  bool coupled = false;
  for (Eigen::Index j = 0; j < k; ++j) {
    // A column's rotations in a loop that vectorises (z_jj, a division by 0, is not
    // one: the diagonal is set below), then its couplings.
    rotations_column(A_in.col(j).data(), B_in.col(j).data(), lambda_[j], lambda_.data(),
                     &vectors(0, j), k);
    for (Eigen::Index i = 0; i < k; ++i)
      if (i != j && !(std::abs(vectors(i, j)) <= kFirstOrderRotation)) {
        coupled = true;
        const Eigen::Index a = root(i), b = root(j);
        if (a != b) group_[std::max(a, b)] = std::min(a, b);
      }
  }
  // Each coupled group G: its block solved exactly (Y_G^T A_GG Y_G = diag(mu),
  // Y_G^T B_GG Y_G = I), and the problem rotated by T = blockdiag(Y_G), in which every
  // remaining coupling is small; first-order theory there, then vectors = T Y'.
  const Eigen::MatrixXd* A = &A_in;
  const Eigen::MatrixXd* B = &B_in;
  ell_ = lambda_;
  groups_.clear();
  if (coupled) {
    members_.clear();
    for (Eigen::Index i = 0; i < k; ++i) members_.push_back({root(i), i});
    std::sort(members_.begin(), members_.end());
    for (size_t first = 0; first < members_.size();) {
      size_t last = first + 1;
      while (last < members_.size() && members_[last].first == members_[first].first) ++last;
      const Eigen::Index g = static_cast<Eigen::Index>(last - first);
      if (g > 1) {
        Eigen::VectorXi idx(g);
        for (Eigen::Index t = 0; t < g; ++t) idx[t] = static_cast<int>(members_[first + t].second);
        groups_.push_back(idx);
      }
      first = last;
    }
    // Each group's block is the input's (the rotations of the other groups touch only
    // their own rows and columns), so the blocks are solved side by side; then A and B
    // are rotated by every group in turn, A beside B.
    const ParallelFor& run = parallel();
    block_solvers_.resize(groups_.size());
    run(groups_.size(), [&](size_t b) {
      block_solvers_[b].compute(A_in(groups_[b], groups_[b]), B_in(groups_[b], groups_[b]));
    });
    for (const auto& block : block_solvers_)
      if (block.info() != Eigen::Success) return false;
    run(2, [&](size_t side) {
      Eigen::MatrixXd& R = side == 0 ? rotated_A_ : rotated_B_;
      R = side == 0 ? A_in : B_in;
      for (size_t b = 0; b < groups_.size(); ++b) {
        const Eigen::VectorXi& idx = groups_[b];
        const Eigen::MatrixXd& Y = block_solvers_[b].eigenvectors();
        R(Eigen::all, idx) = (R(Eigen::all, idx) * Y).eval();
        R(idx, Eigen::all) = (Y.transpose() * R(idx, Eigen::all)).eval();
      }
    });
    for (size_t b = 0; b < groups_.size(); ++b) ell_(groups_[b]) = block_solvers_[b].eigenvalues();
    A = &rotated_A_;
    B = &rotated_B_;
  }
  if (coupled) {
    roots_.resize(static_cast<size_t>(k));
    for (Eigen::Index i = 0; i < k; ++i) roots_[i] = root(i);
  }
  for (Eigen::Index j = 0; j < k; ++j) {
    const double lj = ell_[j];
    if (coupled) {  // the rotations again, in the rotated problem
      rotations_column(A->col(j).data(), B->col(j).data(), lj, ell_.data(), &vectors(0, j), k);
      for (Eigen::Index i = 0; i < k; ++i) {
        if (i == j) continue;
        if (roots_[i] == roots_[j]) {  // inside a group: solved exactly
          vectors(i, j) = 0;
          continue;
        }
        if (!(std::abs(vectors(i, j)) <= kFirstOrderRotation)) return false;
      }
    }
    vectors(j, j) = 1.0 - 0.5 * ((*B)(j, j) - 1.0);
    values[j] = (*A)(j, j) - lj * ((*B)(j, j) - 1.0);
  }
  for (size_t b = 0; b < groups_.size(); ++b)
    vectors(groups_[b], Eigen::all) =
        (block_solvers_[b].eigenvectors() * vectors(groups_[b], Eigen::all)).eval();
  return std::is_sorted(values.data(), values.data() + k) && values.allFinite() &&
         vectors.allFinite();
}

void RitzBasis::rotate(const Eigen::VectorXd& values, const Eigen::MatrixXd& Yc,
                       const Eigen::MatrixXd& W, const std::vector<int>& hat_slots) {
  const Eigen::Index k = lambda_.size();
  const Eigen::Index m = W.rows();
  lambda_ = values;
  update_clusters();
  // The true basis is phi_ * Y_: new basis = [phi_ Y_, E] Yrr, Yrr = [Yc; -W Yc].
  Eigen::MatrixXd Yrr(k + m, k);
  Yrr.topRows(k) = Yc;
  if (m > 0) Yrr.bottomRows(m) = -W * Yc;
  // Y_ Yc by two blocks of columns (each column's sums the same as in one product).
  const Eigen::Index half = k >= kParallelK ? (k / 2) & ~Eigen::Index{7} : k;
  Y_next_.resize(k, k);
  parallel()(half < k ? 2 : 1, [&](size_t part) {
    const Eigen::Index first = part == 0 ? 0 : half, cols = part == 0 ? half : k - half;
    Y_next_.middleCols(first, cols).noalias() = Y_ * Yrr.topRows(k).middleCols(first, cols);
  });
  Y_.swap(Y_next_);
  if (m > 0) {
    // Rows X = Yrr_bottom Y^-1, from Y^T X^T = Yrr_bottom^T (m solves, not an inverse).
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Y_.transpose());
    const Eigen::MatrixXd Xt = lu.solve(Yrr.bottomRows(m).transpose());
    for (Eigen::Index i = 0; i < m; ++i) phi_.row(hat_slots[i]) += Xt.col(i).transpose();
  }
  basis_changed();
  if (++since_flush_ >= flush_every_ || !Y_.allFinite()) flush();
}

}  // namespace specsimp::detail
