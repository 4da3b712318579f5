// SPDX-License-Identifier: GPL-3.0-or-later
// SimplifyOptions::progress reports and cancellation (progress.h).
#include "progress.h"

#include <specsimp/errors.h>

#include <algorithm>

namespace specsimp {

const char* phase_name(SimplifyPhase phase) {
  switch (phase) {
    case SimplifyPhase::Preparing:
      return "preparing";
    case SimplifyPhase::Partitioning:
      return "partitioning";
    case SimplifyPhase::Collapsing:
      return "collapsing";
    case SimplifyPhase::GlobalStage:
      return "global stage";
    case SimplifyPhase::Finishing:
      return "finishing";
  }
  return "?";
}

namespace detail {

/// Below this fraction done the time left is not extrapolated (too noisy).
constexpr double kMinFractionForEstimate = 0.01;

ProgressReporter::ProgressReporter(const SimplifyOptions& options, Index start, Index target,
                                   Clock::time_point t_start)
    : options_(options), start_(start), target_(target), t_start_(t_start), last_(t_start) {}

bool ProgressReporter::report(SimplifyPhase phase, Index vertices, double seconds_left) {
  if (cancelled()) return false;
  const double done = start_ > target_ ? double(start_ - vertices) / double(start_ - target_) : 1.0;
  fraction_ = std::max(fraction_, std::clamp(done, 0.0, 1.0));
  last_ = Clock::now();
  sent_ = true;
  if (!active()) return true;
  SimplifyProgress p;
  p.phase = phase;
  p.fraction = fraction_;
  p.vertices = vertices;
  p.target = target_;
  p.level = level_;
  p.levels = levels_;
  p.seconds_elapsed = std::chrono::duration<double>(last_ - t_start_).count();
  p.seconds_left = seconds_left;
  if (p.seconds_left < 0 && fraction_ >= kMinFractionForEstimate)
    p.seconds_left = fraction_ >= 1.0 ? 0.0 : p.seconds_elapsed * (1.0 - fraction_) / fraction_;
  bool go_on = false;
  try {
    go_on = options_.progress(p);
  } catch (...) {
    error_ = std::current_exception();
  }
  if (!go_on) stop_.store(true, std::memory_order_relaxed);
  return go_on;
}

bool ProgressReporter::report_if_due(SimplifyPhase phase, Index vertices, double seconds_left) {
  if (cancelled()) return false;
  const double since = std::chrono::duration<double>(Clock::now() - last_).count();
  if (sent_ && since < options_.progress_seconds) return true;
  return report(phase, vertices, seconds_left);
}

void ProgressReporter::throw_if_cancelled() const {
  if (!cancelled()) return;
  if (error_) std::rethrow_exception(error_);
  throw Cancelled("cancelled by the progress callback");
}

}  // namespace detail
}  // namespace specsimp
