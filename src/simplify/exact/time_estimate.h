// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the simplify module: the exact engine's estimate of the time left.
#include <specsimp/mesh.h>

#include <algorithm>

namespace specsimp::detail {

/// The exact engine's time estimate (SimplifyProgress::seconds_left's cost model): a partition of
/// a vertices going down to b costs c (a^3 - b^3) / (1 + similar) seconds, p equal
/// partitions p times that of a / p -> b / p; c is calibrated on the collapses so far.
class TimeEstimate {
 public:
  explicit TimeEstimate(int similar) : sweep_(1.0 + std::max(0, similar)) {}

  /// Cost units of a level of `parts` partitions from `from` to `to` vertices in all.
  double units(int parts, Index from, Index to) const {
    const double p = std::max(1, parts), a = double(from) / p, b = double(std::min(from, to)) / p;
    return p * (a * a * a - b * b * b) / sweep_;
  }
  /// Starts a level; `later` are the units of the planned levels after it.
  void start_level(int parts, Index from, Index to, double later) {
    done_before_ += level_done_;
    level_done_ = 0;
    parts_ = parts;
    from_ = from;
    to_ = to;
    later_ = later;
  }
  /// Seconds left after `done` collapses of the current level and `seconds` of work
  /// (negative until a sweep's worth of collapses gives c).
  double seconds_left(Index done, Index total_done, double seconds) {
    level_done_ = units(parts_, from_, from_ - done);
    const double so_far = done_before_ + level_done_;
    if (total_done < sweep_ || !(so_far > 0)) return -1.0;
    return seconds / so_far * (units(parts_, from_ - done, to_) + later_);
  }

 private:
  double sweep_;
  double done_before_ = 0, level_done_ = 0, later_ = 0;
  int parts_ = 1;
  Index from_ = 0, to_ = 0;
};

}  // namespace specsimp::detail
