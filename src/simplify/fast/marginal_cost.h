#pragma once
// Private to the fast engine: the key of a candidate collapse, the increase of the
// partition's spectral cost (L_evd, Eq. 3.1, or L2, against its reference spectrum
// Lambda_in) that the collapse's estimated eigenvalue shifts would cause.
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
  /// Of the current spectrum `lambda` against `lambda_in` (both kept by reference).
  MarginalCost(SpectralCost cost, const Eigen::VectorXd& lambda_in, const Eigen::VectorXd& lambda)
      : cost_(cost), in_(lambda_in), lambda_(lambda) {}

  /// The spectra changed (a refresh or a commit): cache the cost of the current one and
  /// |lambda_in| with its square roots. has_reference false: no Lambda_in yet (cost 0).
  void update(bool has_reference) {
    base_ = has_reference ? distance(in_, lambda_) : 0.0;
    abs_in_ = in_.cwiseAbs();
    sqrt_in_ = abs_in_.cwiseSqrt();
  }

  double distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return spectral_cost(cost_, a, b);
  }

  /// distance(lambda_in, estimate) - distance(lambda_in, lambda).
  double of_estimate(const Eigen::VectorXd& estimate) const {
    return distance(in_, estimate) - base_;
  }

  /// distance(lambda_in, lambda + d) - distance(lambda_in, lambda) without temporaries
  /// (levd()'s terms, with the cached square roots of |lambda_in|): O(k), the heap's key.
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
    return levd_terms(
               k, scale, [&](Eigen::Index i) { return abs_in_[i]; },
               [&](Eigen::Index i) { return sqrt_in_[i]; },
               [&](Eigen::Index i) { return std::abs(lambda_[i] + d[i]); }) -
           base_;
  }

 private:
  SpectralCost cost_;
  const Eigen::VectorXd& in_;
  const Eigen::VectorXd& lambda_;
  double base_ = 0.0;
  Eigen::VectorXd abs_in_, sqrt_in_;
};

}  // namespace specsimp::detail
