// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the library: the comparison methods, behind simplify()'s
// SimplifyMethod::{Qem, Lowpass, Uniform}. Each takes a validated (manifold, oriented)
// input and a resolved target, and fills mesh, P, eigensolves and seconds_simplify of
// the result; simplify() fills the rest.
#include <specsimp/simplify.h>

#include "../progress.h"

namespace specsimp::detail {

/// Counts a baseline's collapses into its progress reports (every `progress_seconds`,
/// looked at every kCollapsesPerClockRead collapses); throws Cancelled (or the
/// callback's exception) out of the collapse loop when the run is cancelled.
class ProgressEvery {
 public:
  static constexpr Index kCollapsesPerClockRead = 64;
  ProgressEvery(ProgressReporter& reporter, Index start) : reporter_(reporter), current_(start) {}
  void step() {
    --current_;
    if (current_ % kCollapsesPerClockRead != 0) return;
    if (!reporter_.report_if_due(SimplifyPhase::Collapsing, current_))
      reporter_.throw_if_cancelled();
  }

 private:
  ProgressReporter& reporter_;
  Index current_;
};


/// Garland-Heckbert plane quadrics with optimal placement (CGAL's
/// Surface_mesh_simplification, bounded normal change). P row of a merged vertex:
/// the weights of the closest point on the collapsed edge to the placed point.
void simplify_qem(const Mesh& input, Index target, const SimplifyOptions& options,
                  ProgressReporter& progress, SimplifyResult& result);

/// Shortest edge first, midpoint, the library's legality checks.
void simplify_uniform(const Mesh& input, Index target, const SimplifyOptions& options,
                      ProgressReporter& progress, SimplifyResult& result);

/// Lescoat et al. 2020, "Spectral Mesh Simplification", from the paper's description:
/// F = first k eigenvectors, Z = M^-1 L F; both are restricted through every collapse
/// (rows of P F and P Z) and a collapse is scored by the local residual
/// sum_w m~_w |(P Z)_w - (M~^-1 L~ P F)_w|^2 over the merged vertex and its ring,
/// midpoint placement, lazily updated priority queue with local updates.
void simplify_lowpass(const Mesh& input, Index target, const SimplifyOptions& options,
                      ProgressReporter& progress, SimplifyResult& result);

}  // namespace specsimp::detail
