// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file spectral_distance.h
/// Distances between two spectra: the cost the simplifiers minimise (thesis Eq. 3.1) and
/// its L2 alternative. (metrics.h, the evaluation, includes this header.)

#include <Eigen/Core>

namespace specsimp {

/// Eq. 3.1: L_evd = 1/2 sum_i (|a_i|^1/2 - |b_i|^1/2)^2 / (|a_i|^1/2 + |b_i|^1/2) over the
/// first min(a.size(), b.size()) entries; a term whose denominator is 0 counts 0, and
/// entries below 1e-10 times the largest magnitude count as exactly 0.
double levd(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

/// Sum of squared differences of the first min(a.size(), b.size()) entries (the
/// thesis's "L2" alternative cost).
double l2_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace specsimp
