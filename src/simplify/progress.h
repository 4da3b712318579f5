// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the library: SimplifyOptions::progress reports and cancellation, shared by
// simplify()'s engines and the baselines.
#include <specsimp/simplify.h>

#include <atomic>
#include <chrono>
#include <exception>

namespace specsimp::detail {

/// Sends SimplifyProgress reports for one run and remembers a cancellation: the
/// callback returned false, or threw (the exception is kept and rethrown by
/// throw_if_cancelled()). Not thread-safe: used by the calling thread only; the engines
/// running on other threads read stop_flag().
class ProgressReporter {
 public:
  using Clock = std::chrono::steady_clock;

  /// A run from `start` vertices to `target`, started at `t_start`.
  ProgressReporter(const SimplifyOptions& options, Index start, Index target,
                   Clock::time_point t_start);

  /// True when a callback is set.
  bool active() const { return static_cast<bool>(options_.progress); }

  /// Reports `vertices` now in `phase`; a negative `seconds_left` is replaced by the
  /// extrapolation elapsed x (1 - fraction) / fraction once a hundredth is done. Returns false
  /// once the run is cancelled (then never calls the callback again).
  bool report(SimplifyPhase phase, Index vertices, double seconds_left = -1);
  /// report() when `progress_seconds` have passed since the last report (or none was
  /// sent yet); true otherwise unless cancelled.
  bool report_if_due(SimplifyPhase phase, Index vertices, double seconds_left = -1);
  /// Sets the level shown by the next reports.
  void set_level(int level, int levels) {
    level_ = level;
    levels_ = levels;
  }
  /// The output is built: the next reports say fraction 1.
  void complete() { fraction_ = 1.0; }
  /// The last fraction reported (reports never go back).
  double fraction() const { return fraction_; }

  bool cancelled() const { return stop_.load(std::memory_order_relaxed); }
  /// Set once cancelled; the engines stop at their next collapse or trial.
  const std::atomic<bool>& stop_flag() const { return stop_; }
  /// Throws the callback's exception, or Cancelled, when the run was cancelled.
  void throw_if_cancelled() const;

 private:
  const SimplifyOptions& options_;
  Index start_, target_;
  Clock::time_point t_start_, last_;
  bool sent_ = false;
  int level_ = 0, levels_ = 0;
  double fraction_ = 0;
  std::atomic<bool> stop_{false};
  std::exception_ptr error_;
};

/// Reports `vertices` in `phase`; ends the run (throws) when it is found cancelled.
inline void report_or_stop(ProgressReporter& reporter, SimplifyPhase phase, Index vertices,
                           double seconds_left = -1) {
  if (!reporter.report(phase, vertices, seconds_left)) reporter.throw_if_cancelled();
}

}  // namespace specsimp::detail
