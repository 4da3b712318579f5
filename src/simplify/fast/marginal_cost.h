// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the fast engine: the key of a candidate collapse, the increase of the
// partition's spectral cost (L_evd, Eq. 3.1, or L2, against its reference spectrum
// Lambda_in) that the collapse's estimated eigenvalue shifts would cause, plus
// FastOptions::step_weight times the cost of the shifts themselves (the distance
// between the spectra before and after, the thesis's key). With a head
// (FastOptions::cost_head), L_evd's terms beyond it are reweighted (weights()).
// Spectra are compared at a scale (FastOptions::scale_invariant): eigenvalues times the
// partition's area over its area at the reference, so that a collapse that shrinks the
// surface is charged for what that does to the eigenvalues of the unit-area mesh (the
// thesis's evaluation, chapter 4); scale 1 compares them as they are.
#include <specsimp/simplify.h>
#include <specsimp/spectral_distance.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "../../metrics/levd_terms.h"
#include "../piece_work.h"

namespace specsimp::detail {

class MarginalCost {
 public:
  /// Of the current spectrum `lambda` against `lambda_in` (both kept by reference);
  /// head: FastOptions::cost_head resolved (0: plain L_evd); step_weight:
  /// FastOptions::step_weight.
  MarginalCost(SpectralCost cost, const Eigen::VectorXd& lambda_in, const Eigen::VectorXd& lambda,
               int head, double step_weight)
      : cost_(cost), in_(lambda_in), lambda_(lambda), head_option_(head), step_(step_weight) {}

  /// The spectra changed (a refresh or a commit): cache the cost of the current one and
  /// |lambda_in|, |scale lambda| and their square roots. has_reference false: no
  /// Lambda_in yet (cost 0). scale: the current spectrum's (1: as it is).
  void update(bool has_reference, double scale = 1.0) {
    scale_ = scale;
    abs_in_ = in_.cwiseAbs();
    sqrt_in_ = abs_in_.cwiseSqrt();
    abs_now_ = (scale * lambda_.array()).abs().matrix();
    sqrt_now_ = abs_now_.cwiseSqrt();
    // The largest magnitudes over the pairs the key compares, which every key needs.
    max_k_ = std::min(in_.size(), lambda_.size());
    max_in_ = max_k_ > 0 ? abs_in_.head(max_k_).maxCoeff() : 0.0;
    max_now_ = max_k_ > 0 ? abs_now_.head(max_k_).maxCoeff() : 0.0;
    weights();
    base_ = has_reference ? distance(lambda_, scale) : 0.0;
  }

  /// The key of an estimated spectrum at scale `scale` (the partition's after the
  /// collapse): distance(lambda_in, estimate) - distance(lambda_in, lambda) +
  /// step_weight distance(lambda, estimate).
  double of_estimate(const Eigen::VectorXd& estimate, double scale = 1.0) const {
    // Without a step, distance() as before: its L2 sum (Eigen's) rounds unlike key()'s
    // loop, and the outputs stay byte-identical.
    if (!(step_ > 0)) return distance(estimate, scale) - base_;
    return key([&](Eigen::Index i) { return scale * estimate[i]; },
               [&](Eigen::Index i) { return scale * estimate[i] - scale_ * lambda_[i]; });
  }

  /// of_estimate(lambda + d, scale) without temporaries: O(k), the heap's key.
  double of_shifts(const double* d, double scale = 1.0) const {
    return key([&](Eigen::Index i) { return scale * (lambda_[i] + d[i]); },
               [&](Eigen::Index i) { return scale * (lambda_[i] + d[i]) - scale_ * lambda_[i]; });
  }

 private:
  /// of_estimate() of the spectrum after(i), shift(i) = after(i) - the current (scaled)
  /// lambda_i.
  template <class After, class Shift>
  double key(After after, Shift shift) const {
    const Eigen::Index k = std::min(in_.size(), lambda_.size());
    if (k == 0) return 0.0 - base_;
    if (cost_ == SpectralCost::L2) {
      double sum = 0.0, step = 0.0;
      for (Eigen::Index i = 0; i < k; ++i) {
        sum += (in_[i] - after(i)) * (in_[i] - after(i));
        step += shift(i) * shift(i);
      }
      return sum - base_ + step_ * step;
    }
    double to_in = 0.0, to_now = 0.0;
    levd_of(k, after, to_in, step_ > 0 ? &to_now : nullptr);
    if (!(step_ > 0)) return to_in - base_;
    return (to_in - base_) + step_ * to_now;
  }

  /// The spectral cost of scale b against lambda_in: L_evd (Eq. 3.1; weighted with a
  /// head) or L2.
  double distance(const Eigen::VectorXd& b, double scale) const {
    if (cost_ == SpectralCost::L2)
      return spectral_cost(cost_, in_, scale == 1.0 ? b : (scale * b).eval());
    const Eigen::Index k = std::min(in_.size(), b.size());
    double to_in = 0.0;
    if (k > 0)
      levd_of(
          k, [&](Eigen::Index i) { return scale * b[i]; }, to_in, nullptr);
    return to_in;
  }

  /// L_evd (weighted by w_) over the first k pairs (k > 0) of lambda_in and a spectrum of
  /// magnitudes |after(i)|, into to_in; with to_now, also of the current (scaled)
  /// spectrum and that one. The magnitudes and their square roots once, then each
  /// distance's terms in a loop that vectorises, summed in order (levd()'s terms).
  template <class After>
  void levd_of(Eigen::Index k, After after, double& to_in, double* to_now) const {
    KeyBuffers buffers(k);
    double* b = buffers.b;
    double* sqrt_b = buffers.sqrt_b;
    double max_after = 0.0;
    for (Eigen::Index i = 0; i < k; ++i) {
      b[i] = std::abs(after(i));
      max_after = std::max(max_after, b[i]);
    }
    // Eigen's packet square root (IEEE, the same values as std::sqrt): a loop of
    // std::sqrt stays scalar, as it may set errno.
    Eigen::Map<Eigen::ArrayXd>(sqrt_b, k) = Eigen::Map<const Eigen::ArrayXd>(b, k).sqrt();
    const bool cached = k == max_k_;  // update()'s maxima (always, between updates)
    const double tiny_in =
        kLevdZero * std::max(cached ? max_in_ : abs_in_.head(k).maxCoeff(), max_after);
    to_in = 0.5 * sum_terms(k, abs_in_.data(), sqrt_in_.data(), b, sqrt_b, tiny_in, buffers.terms);
    if (!to_now) return;
    const double tiny_now =
        kLevdZero * std::max(cached ? max_now_ : abs_now_.head(k).maxCoeff(), max_after);
    *to_now =
        0.5 * sum_terms(k, abs_now_.data(), sqrt_now_.data(), b, sqrt_b, tiny_now, buffers.terms);
  }

  /// levd_of()'s work space: on the stack up to kStackK eigenvalues (the defaults track
  /// at most 100), on the heap beyond.
  struct KeyBuffers {
    static constexpr Eigen::Index kStackK = 128;
    explicit KeyBuffers(Eigen::Index k) {
      const Eigen::Index n = std::max(k, kStackK);
      if (k > kStackK) heap.resize(static_cast<size_t>(3 * n));
      double* base = k > kStackK ? heap.data() : stack;
      b = base;
      sqrt_b = base + n;
      terms = base + 2 * n;
    }
    double stack[3 * kStackK];
    std::vector<double> heap;
    double *b, *sqrt_b, *terms;
  };

  /// The weighted sum of levd_term(a_i, sqrt_a_i, b_i, sqrt_b_i, tiny, w_i) over i < k, in
  /// order; `terms` is k entries of work space.
  /// (Restricted pointers: the terms do not overlap the inputs, and the loop of terms
  /// vectorises.)
  double sum_terms(Eigen::Index k, const double* __restrict a, const double* __restrict sqrt_a,
                   const double* __restrict b, const double* __restrict sqrt_b, double tiny,
                   double* __restrict terms) const {
    const double* __restrict w = w_.data();
    for (Eigen::Index i = 0; i < k; ++i)
      terms[i] = levd_term(a[i], sqrt_a[i], b[i], sqrt_b[i], tiny, w[i]);
    double sum = 0.0;
    for (Eigen::Index i = 0; i < k; ++i) sum += terms[i];
    return sum;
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
  double scale_ = 1.0;  ///< the current spectrum's (update())
  Eigen::VectorXd abs_in_, sqrt_in_, abs_now_, sqrt_now_;
  /// The largest of abs_in_ and abs_now_ over their first max_k_ entries (update()).
  Eigen::Index max_k_ = -1;
  double max_in_ = 0.0, max_now_ = 0.0;
  int head_option_ = 0;
  double step_ = 0.0;
  Eigen::VectorXd w_;  ///< per term (weights())
};

}  // namespace specsimp::detail
