#pragma once
// What `specsimp simplify` tells a person at a terminal while it runs and when it is done:
// one progress line (phase, share done, elapsed time, time left) and, at the end, the
// files written and the quality of the result in words.
#include <specsimp/metrics.h>
#include <specsimp/simplify.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace specsimp::cli {

/// "0:07", "1:18", "1:02:03" (h:mm:ss from an hour on).
std::string clock_text(double seconds);

/// The text of a simplification report, e.g. "simplifying, level 1 of 2: 88631 -> 20000
/// vertices" or "global stage: 2400 -> 600 vertices".
std::string simplify_phase_text(const SimplifyProgress& p);

/// The progress line without the bar: " 35%  0:42 elapsed, ~1:18 left  <phase>" (the
/// numbers first: a narrow terminal cuts the end of the line). `fraction` negative: no
/// share known (none shown); `seconds_left` negative: unknown.
std::string progress_text(const std::string& phase, double fraction, double elapsed,
                          double seconds_left);

/// One line on stderr, redrawn in place, while stderr is a terminal (otherwise silent):
/// the current phase with the share done and a bar when the phase reports one, the
/// time since the run started and the time left when known. A thread of its own redraws
/// it twice a second, so that the elapsed time also moves through the phases that report
/// nothing (reading, the evaluation, writing). Thread-safe.
class ProgressLine {
 public:
  using Clock = std::chrono::steady_clock;

  /// Draws only when `enabled` and stderr is a terminal; times count from `start`.
  ProgressLine(bool enabled, Clock::time_point start);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool enabled() const { return enabled_; }
  /// A phase that reports no share done ("reading bunny.off", "evaluation").
  void phase(std::string text);
  /// A report of simplify(): its phase, share done and time left.
  void update(const SimplifyProgress& p);
  /// Prints `line` (a warning) on a line of its own; the progress line follows it.
  void print(const std::string& line);
  /// Clears the line and stops redrawing.
  void finish();

 private:
  void draw_locked();
  void tick();

  bool enabled_;
  Clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false, drawn_ = false;
  std::string phase_;
  double fraction_ = -1, seconds_left_ = -1;
  Clock::time_point left_at_;  ///< when seconds_left_ was reported
  std::thread thread_;
};

/// A verdict on the result in words, from the mean relative error of the first
/// eigenvalues (SpectralEvaluation::eig_rel_err_first) on a fixed scale, e.g. "very good: the
/// first 15 eigenvalues are within 0.73 % of the input's on average (the first 100
/// within 6.2 %)". Says so too when the output has another number of components than
/// the input (zero eigenvalues).
std::string quality_words(const SpectralEvaluation& e);

/// "wrote out.off (the mesh), P.mtx (the projection P)": `files` as (path, what).
std::string written_files_line(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace specsimp::cli
