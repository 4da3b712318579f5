// The fast engine's tracked eigenbasis (ritz_basis.h).
#include "ritz_basis.h"

#include <specsimp/errors.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>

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
  if (cache_stamp_[s] != epoch_) {
    SPECSIMP_ASSERT(!read_only_, "Ritz row not cached before a parallel estimate");
    cache_.row(s).noalias() = phi_.row(s) * Y_;
    cache_stamp_[s] = epoch_;
  }
  return cache_.row(s);
}

void RitzBasis::warm_cache() const {
  for (Eigen::Index i = 0; i < phi_.rows(); ++i) ritz(static_cast<int>(i));
}

void RitzBasis::basis_changed() {
  ++epoch_;
  if (cache_.rows() != phi_.rows() || cache_.cols() != phi_.cols()) {
    cache_.resize(phi_.rows(), phi_.cols());
    cache_stamp_.assign(static_cast<size_t>(phi_.rows()), epoch_ - 1);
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
  {
    vectors.resize(k, k);
    values.resize(k);
    bool small = true;
    for (Eigen::Index j = 0; j < k && small; ++j) {
      const double lj = lambda_[j];
      for (Eigen::Index i = 0; i < k; ++i) {
        if (i == j) continue;
        const double r = 0.5 * ((Af(i, j) + Af(j, i)) - lj * (Bf(i, j) + Bf(j, i)));
        const double z = r / (lj - lambda_[i]);
        if (!(std::abs(z) <= kFirstOrderRotation)) {
          small = false;
          break;
        }
        vectors(i, j) = z;
      }
      vectors(j, j) = 1.0 - 0.5 * (Bf(j, j) - 1.0);
      values[j] = Af(j, j) - lj * (Bf(j, j) - 1.0);
    }
    if (small && std::is_sorted(values.data(), values.data() + k) && values.allFinite())
      return true;
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> rr(0.5 * (Af + Af.transpose()),
                                                               0.5 * (Bf + Bf.transpose()));
  if (rr.info() != Eigen::Success || !rr.eigenvalues().allFinite()) return false;
  values = rr.eigenvalues().head(k);
  vectors = rr.eigenvectors();
  return true;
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
  Y_ = (Y_ * Yrr.topRows(k)).eval();
  if (m > 0) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Y_);
    const Eigen::MatrixXd Yinv = lu.inverse();
    for (Eigen::Index i = 0; i < m; ++i) phi_.row(hat_slots[i]) += Yrr.row(k + i) * Yinv;
  }
  basis_changed();
  if (++since_flush_ >= flush_every_ || !Y_.allFinite()) flush();
}

}  // namespace specsimp::detail
