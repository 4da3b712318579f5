// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file hks_colors.h
/// The colours of `compare`'s heat kernel signature files hks_<input|method>.ply: one
/// scale for all, set by the input's values (log when they span more than 100:1), through
/// matplotlib's viridis. The same rule as scripts/specsimp_plots/figures.py (hks_norm, the
/// PNG renders), so that the PLYs and the pictures agree; plots_test checks that they do.

#include <Eigen/Core>

namespace specsimp::cli {

/// A colour scale: values in [lo, hi] map to 0..1, on log10 when `log`; others clip.
struct HksScale {
  bool log = false;
  double lo = 0, hi = 1;
};

/// The scale of the input's HKS `values`: [min, max], or on a log scale
/// [max(smallest positive, 1e-6 max), max] when max / that > 100.
HksScale hks_scale(const Eigen::VectorXd& values);

/// #values by 3 RGB in [0,1]: viridis at the scale's position of each value (the
/// colour write_mesh writes to PLY).
Eigen::MatrixXd hks_colors(const HksScale& scale, const Eigen::VectorXd& values);

}  // namespace specsimp::cli
