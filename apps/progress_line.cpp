// The progress line and the closing words of `specsimp simplify` (progress_line.h).
#include "progress_line.h"

#include <specsimp/errors.h>

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace specsimp::cli {
namespace {

/// Columns of the terminal on stderr (80 when unknown).
int terminal_columns() {
  winsize w{};
  if (ioctl(2, TIOCGWINSZ, &w) == 0 && w.ws_col > 0) return w.ws_col;
  return 80;
}

/// `text` cut to at most `columns` characters (UTF-8 sequences kept whole).
std::string fit(const std::string& text, int columns) {
  int chars = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    if ((static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) continue;  // continuation byte
    if (++chars > columns) return text.substr(0, i);
  }
  return text;
}

std::string percent(double fraction) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g %%", 100 * fraction);
  if (fraction >= 0.1) std::snprintf(buf, sizeof buf, "%.1f %%", 100 * fraction);
  return buf;
}

}  // namespace

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(seconds, 0.0));
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

std::string simplify_phase_text(const SimplifyProgress& p) {
  const std::string counts =
      std::to_string(p.vertices) + " -> " + std::to_string(p.target) + " vertices";
  switch (p.phase) {
    case SimplifyPhase::Preparing:
      return "simplifying: preparing";
    case SimplifyPhase::Partitioning:
      return "simplifying: partitioning (" + counts + ")";
    case SimplifyPhase::Collapsing:
      if (p.levels > 1)
        return "simplifying, level " + std::to_string(p.level + 1) + " of " +
               std::to_string(p.levels) + ": " + counts;
      return "simplifying: " + counts;
    case SimplifyPhase::GlobalStage:
      return "simplifying, global stage: " + counts;
    case SimplifyPhase::Finishing:
      return "simplifying: building the output";
  }
  return "simplifying";
}

std::string progress_text(const std::string& phase, double fraction, double elapsed,
                          double seconds_left) {
  std::string text;
  if (fraction >= 0) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%3d%%  ", static_cast<int>(100 * std::min(fraction, 1.0)));
    text = buf;
  }
  text += clock_text(elapsed) + " elapsed";
  if (seconds_left >= 0)
    text += ", ~" + clock_text(seconds_left) + " left";
  else if (fraction >= 0 && fraction < 1)
    text += ", time left not known yet";
  return text + "  " + phase;
}

ProgressLine::ProgressLine(bool enabled, Clock::time_point start)
    : enabled_(enabled && isatty(2)), start_(start) {
  if (enabled_) thread_ = std::thread([this] { tick(); });
}

ProgressLine::~ProgressLine() { finish(); }

void ProgressLine::phase(std::string text) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  phase_ = std::move(text);
  fraction_ = seconds_left_ = -1;
  draw_locked();
}

void ProgressLine::update(const SimplifyProgress& p) {
  if (!enabled_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  phase_ = simplify_phase_text(p);
  fraction_ = p.fraction;
  seconds_left_ = p.seconds_left;
  left_at_ = Clock::now();
  draw_locked();
}

void ProgressLine::print(const std::string& line) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (drawn_) std::fputs("\r\033[K", stderr);
  std::fprintf(stderr, "%s\n", line.c_str());
  drawn_ = false;
  if (enabled_ && !stop_) draw_locked();
}

void ProgressLine::finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_) return;
    stop_ = true;
    if (drawn_) std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    drawn_ = false;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ProgressLine::draw_locked() {
  if (stop_ || phase_.empty()) return;
  const auto now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  // The time left counts down between the reports that renew it.
  const double left =
      seconds_left_ < 0
          ? -1
          : std::max(0.0, seconds_left_ - std::chrono::duration<double>(now - left_at_).count());
  const std::string text = progress_text(phase_, fraction_, elapsed, left);
  const int columns = terminal_columns() - 1;
  std::string line = text;
  // The bar only when the whole line fits with it (the percentage says the same).
  if (fraction_ >= 0) {
    const int width = 20, filled = static_cast<int>(std::clamp(fraction_, 0.0, 1.0) * width);
    const std::string bar =
        "[" + std::string(filled, '#') + std::string(width - filled, '-') + "] ";
    if (fit(bar + text, columns).size() == bar.size() + text.size()) line = bar + text;
  }
  std::fprintf(stderr, "\r%s\033[K", fit(line, columns).c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressLine::tick() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, std::chrono::milliseconds(500));
    draw_locked();
  }
}

std::string quality_words(const SpectralEvaluation& e) {
  if (e.k_levd_used < 1 || !std::isfinite(e.eig_rel_err_first)) return "";
  // The scale: the mean relative error of the first eigenvalues (the low frequencies the
  // simplifiers preserve). Its bands put the default engine's results on the thesis set
  // in "very good" and QEM's mostly in "good" (bench/results/quality.md).
  const double err = e.eig_rel_err_first;
  const char* verdict = err <= 0.01   ? "very good"
                        : err <= 0.03 ? "good"
                        : err <= 0.10 ? "fair"
                                      : "poor";
  std::string text = std::string("quality: ") + verdict + ": the first " +
                     std::to_string(e.k_levd_used) + " eigenvalues are within " + percent(err) +
                     " of the input's on average";
  if (e.compared > e.k_levd_used && std::isfinite(e.eig_rel_err_all))
    text += ", the first " + std::to_string(e.compared) + " within " + percent(e.eig_rel_err_all);
  text += " (mean relative error: up to 1 % very good, 3 % good, 10 % fair, beyond poor)";
  if (e.coarse_zero_eigenvalues != e.fine_zero_eigenvalues)
    text += "; the output has " + std::to_string(e.coarse_zero_eigenvalues) +
            " connected pieces (zero eigenvalues), the input " +
            std::to_string(e.fine_zero_eigenvalues);
  return text;
}

std::string written_files_line(const std::vector<std::pair<std::string, std::string>>& files) {
  std::string text = "wrote ";
  for (size_t i = 0; i < files.size(); ++i)
    text += (i ? ", " : "") + printable(files[i].first) + " (" + files[i].second + ")";
  return text;
}

}  // namespace specsimp::cli
