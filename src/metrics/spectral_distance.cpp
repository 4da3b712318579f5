// SPDX-License-Identifier: GPL-3.0-or-later
// Distances between spectra (spectral_distance.h).
#include <specsimp/spectral_distance.h>

#include <algorithm>
#include <cmath>

#include "levd_terms.h"

namespace specsimp {

double levd(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  // Eq. 3.1
  const Eigen::Index k = std::min(a.size(), b.size());
  if (k == 0) return 0.0;
  const double scale = std::max(a.head(k).cwiseAbs().maxCoeff(), b.head(k).cwiseAbs().maxCoeff());
  return detail::levd_terms(
      k, scale, [&](Eigen::Index i) { return std::abs(a[i]); },
      [&](Eigen::Index i) { return std::sqrt(std::abs(a[i])); },
      [&](Eigen::Index i) { return std::abs(b[i]); });
}

double l2_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::Index k = std::min(a.size(), b.size());
  return (a.head(k) - b.head(k)).squaredNorm();
}

}  // namespace specsimp
