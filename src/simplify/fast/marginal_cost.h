#pragma once
// Private to the fast engine: the key of a candidate collapse, the increase of the
// partition's spectral cost (L_evd, Eq. 3.1, or L2, against its reference spectrum
// Lambda_in) that the collapse's estimated eigenvalue shifts would cause. With a head
// (FastOptions::cost_head), L_evd's terms beyond it are reweighted (weights()).
#include <specsimp/simplify.h>
#include <specsimp/spectral_distance.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "../../metrics/levd_terms.h"
#include "../partition_work.h"

namespace specsimp::detail {

class MarginalCost {
 public:
  /// Of the current spectrum `lambda` against `lambda_in` (both kept by reference);
  /// head: FastOptions::cost_head resolved (0: plain L_evd).
  MarginalCost(SpectralCost cost, const Eigen::VectorXd& lambda_in, const Eigen::VectorXd& lambda,
               int head)
      : cost_(cost), in_(lambda_in), lambda_(lambda), head_option_(head) {}

  /// The spectra changed (a refresh or a commit): cache the cost of the current one and
  /// |lambda_in| with its square roots. has_reference false: no Lambda_in yet (cost 0).
  void update(bool has_reference) {
    abs_in_ = in_.cwiseAbs();
    sqrt_in_ = abs_in_.cwiseSqrt();
    weights();
    base_ = has_reference ? distance(in_, lambda_) : 0.0;
  }

  /// The spectral cost of b against a: L_evd (Eq. 3.1; weighted with a head) or L2.
  double distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    if (cost_ == SpectralCost::L2 || head_ <= 0) return spectral_cost(cost_, a, b);
    const Eigen::Index k = std::min(a.size(), b.size());
    if (k == 0) return 0.0;
    const double scale =
        std::max(a.head(k).cwiseAbs().maxCoeff(), b.head(k).cwiseAbs().maxCoeff());
    return weighted_levd_terms(
        k, scale, [&](Eigen::Index i) { return std::abs(a[i]); },
        [&](Eigen::Index i) { return std::sqrt(std::abs(a[i])); },
        [&](Eigen::Index i) { return std::abs(b[i]); }, [&](Eigen::Index i) { return w_[i]; });
  }

  /// distance(lambda_in, estimate) - distance(lambda_in, lambda).
  double of_estimate(const Eigen::VectorXd& estimate) const {
    return distance(in_, estimate) - base_;
  }

  /// distance(lambda_in, lambda + d) - distance(lambda_in, lambda) without temporaries
  /// (levd()'s terms, with the cached square roots of |lambda_in|, weighted with a
  /// head): O(k), the heap's key.
  double of_shifts(const double* d) const {
    const Eigen::Index k = std::min(in_.size(), lambda_.size());
    if (k == 0) return 0.0 - base_;
    if (cost_ == SpectralCost::L2) {
      double sum = 0.0;
      for (Eigen::Index i = 0; i < k; ++i)
        sum += (in_[i] - (lambda_[i] + d[i])) * (in_[i] - (lambda_[i] + d[i]));
      return sum - base_;
    }
    double scale = abs_in_.head(k).maxCoeff();
    for (Eigen::Index i = 0; i < k; ++i) scale = std::max(scale, std::abs(lambda_[i] + d[i]));
    return weighted_levd_terms(
               k, scale, [&](Eigen::Index i) { return abs_in_[i]; },
               [&](Eigen::Index i) { return sqrt_in_[i]; },
               [&](Eigen::Index i) { return std::abs(lambda_[i] + d[i]); },
               [&](Eigen::Index i) { return w_[i]; }) -
           base_;
  }

  /// The terms' weights (FastOptions::cost_head): 1 in the head; beyond it, for a
  /// relative error e, L_evd's term is about sqrt(lambda_i) e^2 / 8, so weight
  /// (head / k) sqrt(lambda_head / lambda_i) counts e as the head's last eigenvalue
  /// would, scaled so that the tail's total weight is about the head's.
  void weights() {
    const Eigen::Index k = in_.size();
    w_.setOnes(k);
    head_ = static_cast<int>(std::min<Eigen::Index>(std::max(head_option_, 0), k));
    if (head_ == 0 || head_ == k) {
      head_ = 0;  // plain L_evd
      return;
    }
    const double beta = static_cast<double>(head_) / static_cast<double>(k);
    const double tiny = kLevdZero * abs_in_.maxCoeff();
    const double last = abs_in_[head_ - 1];
    for (Eigen::Index i = head_; i < k; ++i)
      w_[i] = abs_in_[i] > tiny && last > tiny ? beta * std::sqrt(last / abs_in_[i]) : beta;
  }

 private:
  SpectralCost cost_;
  const Eigen::VectorXd& in_;
  const Eigen::VectorXd& lambda_;
  double base_ = 0.0;
  Eigen::VectorXd abs_in_, sqrt_in_;
  int head_option_ = 0;
  int head_ = 0;  ///< in effect (0: plain L_evd)
  Eigen::VectorXd w_;
};

}  // namespace specsimp::detail
