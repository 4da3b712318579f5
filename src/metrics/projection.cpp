// SPDX-License-Identifier: GPL-3.0-or-later
#include <specsimp/errors.h>
#include <specsimp/projection.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace specsimp {

void check_projection(const Eigen::SparseMatrix<double>& P, Index coarse, Index fine) {
  constexpr double kRowSumTolerance = 1e-9;
  constexpr double kNegativeTolerance = 1e-12;
  if (P.rows() != coarse || P.cols() != fine)
    throw InputError("projection P is " + std::to_string(P.rows()) + " x " +
                     std::to_string(P.cols()) + " but the meshes need " + std::to_string(coarse) +
                     " x " + std::to_string(fine) + " (coarse x fine)");
  std::vector<double> row_sum(static_cast<std::size_t>(coarse), 0.0);
  for (Eigen::Index j = 0; j < P.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(P, j); it; ++it) {
      const double v = it.value();
      if (!std::isfinite(v) || v < -kNegativeTolerance) {
        char buffer[64];
        std::snprintf(buffer, sizeof buffer, "%.17g", v);
        throw InputError("projection P entry (" + std::to_string(it.row()) + ", " +
                         std::to_string(it.col()) + ") is " + buffer +
                         " (entries must be finite and non-negative)");
      }
      row_sum[static_cast<std::size_t>(it.row())] += v;
    }
  for (Index i = 0; i < coarse; ++i) {
    const double s = row_sum[static_cast<std::size_t>(i)];
    if (std::abs(s - 1.0) > kRowSumTolerance) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%.17g", s);
      throw InputError("projection P row " + std::to_string(i) + " sums to " + buffer +
                       " (each row must sum to 1: a coarse vertex is a combination of fine ones)");
    }
  }
}

}  // namespace specsimp
