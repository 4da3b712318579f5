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
    base_ = has_reference ? distance(lambda_) : 0.0;
  }

  /// distance(lambda_in, estimate) - distance(lambda_in, lambda).
  double of_estimate(const Eigen::VectorXd& estimate) const { return distance(estimate) - base_; }

  /// distance(lambda_in, lambda + d) - distance(lambda_in, lambda) without temporaries:
  /// O(k), the heap's key.
  double of_shifts(const double* d) const {
    const Eigen::Index k = std::min(in_.size(), lambda_.size());
    if (k == 0) return 0.0 - base_;
    if (cost_ == SpectralCost::L2) {
      double sum = 0.0;
      for (Eigen::Index i = 0; i < k; ++i)
        sum += (in_[i] - (lambda_[i] + d[i])) * (in_[i] - (lambda_[i] + d[i]));
      return sum - base_;
    }
    return levd_to_in(k, [&](Eigen::Index i) { return std::abs(lambda_[i] + d[i]); }) - base_;
  }

 private:
  /// The spectral cost of b against lambda_in: L_evd (Eq. 3.1; weighted with a head) or
  /// L2.
  double distance(const Eigen::VectorXd& b) const {
    if (cost_ == SpectralCost::L2) return spectral_cost(cost_, in_, b);
    const Eigen::Index k = std::min(in_.size(), b.size());
    return k == 0 ? 0.0 : levd_to_in(k, [&](Eigen::Index i) { return std::abs(b[i]); });
  }

  /// levd()'s terms over the first k pairs (k > 0) of lambda_in and a spectrum of
  /// magnitudes abs_b(i), with the cached |lambda_in| and square roots, weighted by w_.
  template <class AbsB>
  double levd_to_in(Eigen::Index k, AbsB abs_b) const {
    double scale = abs_in_.head(k).maxCoeff();
    for (Eigen::Index i = 0; i < k; ++i) scale = std::max(scale, abs_b(i));
    return weighted_levd_terms(
        k, scale, [&](Eigen::Index i) { return abs_in_[i]; },
        [&](Eigen::Index i) { return sqrt_in_[i]; }, abs_b, [&](Eigen::Index i) { return w_[i]; });
  }

  /// The terms' weights (FastOptions::cost_head): 1 in the head (and everywhere without
  /// one); beyond it, for a relative error e, L_evd's term is about sqrt(lambda_i) e^2 / 8,
  /// so weight (head / k) sqrt(lambda_head / lambda_i) counts e as the head's last
  /// eigenvalue would, scaled so that the tail's total weight is about the head's.
  void weights() {
    const Eigen::Index k = in_.size();
    w_.setOnes(k);
    const Eigen::Index head = std::min<Eigen::Index>(std::max(head_option_, 0), k);
    if (head == 0 || head == k) return;  // plain L_evd
    const double beta = static_cast<double>(head) / static_cast<double>(k);
    const double tiny = kLevdZero * abs_in_.maxCoeff();
    const double last = abs_in_[head - 1];
    for (Eigen::Index i = head; i < k; ++i)
      w_[i] = abs_in_[i] > tiny && last > tiny ? beta * std::sqrt(last / abs_in_[i]) : beta;
  }

  SpectralCost cost_;
  const Eigen::VectorXd& in_;
  const Eigen::VectorXd& lambda_;
  double base_ = 0.0;
  Eigen::VectorXd abs_in_, sqrt_in_;
  int head_option_ = 0;
  Eigen::VectorXd w_;  ///< per term (weights())
};

}  // namespace specsimp::detail
