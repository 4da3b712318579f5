// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the library: the terms of L_evd (Eq. 3.1), shared by levd() and the fast
// engine's allocation-free cost of shifted eigenvalues (simplify/fast/spectral_cost.h),
// so both count the same pairs the same way.
#include <Eigen/Core>

#include <cmath>

namespace specsimp::detail {

/// Entries within this fraction of the largest magnitude count as exactly 0: the square
/// root would otherwise turn round-off (a component's zero eigenvalue at 1e-14) into 1e-7.
inline constexpr double kLevdZero = 1e-10;

/// Term i of L_evd, before the factor 1/2: magnitudes a and b with square roots sqrt_a
/// and sqrt_b, entries at most `tiny` counted as 0, times `weight` (0 when both are 0).
/// Branch-free (the division always runs, by 1 where the term is 0), so that a loop of
/// terms vectorises.
inline double levd_term(double a, double sqrt_a, double b, double sqrt_b, double tiny,
                        double weight) {
  const double sa = a <= tiny ? 0.0 : sqrt_a, sb = b <= tiny ? 0.0 : sqrt_b;
  const double den = sa + sb;
  const double term = weight * (sa - sb) * (sa - sb) / (den > 0 ? den : 1.0);
  return den > 0 ? term : 0.0;
}

/// L_evd over k pairs whose magnitudes are abs_a(i) and abs_b(i), `scale` the largest of
/// them all; sqrt_a(i) is sqrt(abs_a(i)) (a caller may cache it); term i multiplied by
/// weight(i) (the fast engine's cost head).
template <class AbsA, class SqrtA, class AbsB, class Weight>
double weighted_levd_terms(Eigen::Index k, double scale, AbsA abs_a, SqrtA sqrt_a, AbsB abs_b,
                           Weight weight) {
  const double tiny = kLevdZero * scale;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < k; ++i) {
    const double b = abs_b(i);
    sum += levd_term(abs_a(i), sqrt_a(i), b, std::sqrt(b), tiny, weight(i));
  }
  return 0.5 * sum;
}

/// Eq. 3.1's terms, unweighted (weight 1 multiplies exactly).
template <class AbsA, class SqrtA, class AbsB>
double levd_terms(Eigen::Index k, double scale, AbsA abs_a, SqrtA sqrt_a, AbsB abs_b) {
  return weighted_levd_terms(k, scale, abs_a, sqrt_a, abs_b, [](Eigen::Index) { return 1.0; });
}

}  // namespace specsimp::detail
