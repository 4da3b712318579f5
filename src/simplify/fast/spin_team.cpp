// SPDX-License-Identifier: GPL-3.0-or-later
// Helpers for the pieces still running (spin_team.h).
#include "spin_team.h"

#include <algorithm>
#include <chrono>
#include <thread>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace specsimp::detail {

void wait_turn(int turn) {
#if defined(__x86_64__) || defined(__i386__)
  if (turn < SpinTeam::kPauses) {
    _mm_pause();
    return;
  }
#endif
  (void)turn;
  std::this_thread::yield();
}

SpinTeam::SpinTeam(int capacity)
    : state_(static_cast<size_t>(std::max(capacity, 0))), owner_(std::this_thread::get_id()) {
  for (auto& s : state_) s.store(kEmpty);
}

SpinTeam::~SpinTeam() { close(); }

void SpinTeam::close() {
  quit_.store(true);
  retire();
  for (int turn = 0; serving_.load() > 0; ++turn) wait_turn(turn);
}

int SpinTeam::helpers() const {
  int count = 0;
  for (const auto& s : state_) count += s.load(std::memory_order_relaxed) != kEmpty;
  return count;
}

void SpinTeam::run(size_t n, const std::function<void(size_t, int)>& body) {
  if (retired_.load(std::memory_order_relaxed)) {
    for (size_t i = 0; i < n; ++i) body(i, 0);
    return;
  }
  body_ = &body;
  n_ = n;
  error_ = nullptr;
  next_.store(0, std::memory_order_relaxed);
  // Every helper serving now joins: a free one at once, a sleeping one once woken (a
  // refresh's eigensolve puts them to sleep; the rebuild after it is a long loop).
  bool asleep = false;
  int claimed = 0;
  if (n > 1)
    for (auto& s : state_) {
      // Counted busy before the claim, so that it cannot finish first; a failed claim
      // reloads the state (a free helper may have gone to sleep meanwhile: claim it
      // asleep).
      for (int seen = s.load(std::memory_order_acquire); seen == kFree || seen == kAsleep;) {
        busy_.fetch_add(1, std::memory_order_relaxed);
        if (s.compare_exchange_strong(seen, kClaimed, std::memory_order_acq_rel)) {
          asleep |= seen == kAsleep;
          ++claimed;
          break;
        }
        busy_.fetch_sub(1, std::memory_order_relaxed);
      }
    }
  if (asleep) {
    { const std::lock_guard<std::mutex> lock(mutex_); }
    wake_.notify_all();
  }
  work(0);
  // A helper still busy finishes an estimate of microseconds, unless the machine is
  // oversubscribed and it lost its core (wait_turn() then gives ours up).
  const auto waited_from = std::chrono::steady_clock::now();
  for (int turn = 0; busy_.load(std::memory_order_acquire) > 0; ++turn) wait_turn(turn);
  body_ = nullptr;
  if (claimed > 0) {
    ++loops_;
    const double waited =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - waited_from).count();
    if (waited > kSlowWaitSeconds && ++slow_loops_ * 50 > loops_ + 100) retire();
  }
  if (error_) std::rethrow_exception(error_);
}

void SpinTeam::retire() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    retired_.store(true);
  }
  wake_.notify_all();
}

void SpinTeam::work(int member) {
  for (size_t i = next_.fetch_add(1, std::memory_order_relaxed); i < n_;
       i = next_.fetch_add(1, std::memory_order_relaxed)) {
    try {
      (*body_)(i, member);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(error_mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }
}

bool SpinTeam::serve() {
  serving_.fetch_add(1);
  struct Leave {
    std::atomic<int>& serving;
    ~Leave() { serving.fetch_sub(1); }
  } leave{serving_};
  if (retired_.load() || std::this_thread::get_id() == owner_) return false;
  int member = 0;
  for (size_t m = 0; m < state_.size() && member == 0; ++m) {
    int expected = kEmpty;
    if (state_[m].compare_exchange_strong(expected, kFree)) member = static_cast<int>(m) + 1;
  }
  if (member == 0) return false;
  std::atomic<int>& state = state_[static_cast<size_t>(member - 1)];
  using Clock = std::chrono::steady_clock;
  for (;;) {
    // Free: wait until claimed, for at most kSpinSeconds awake, then asleep.
    const Clock::time_point idle_since = Clock::now();
    bool claimed = false;
    for (int turn = 0; !retired_.load(std::memory_order_relaxed); ++turn) {
      if (state.load(std::memory_order_acquire) == kClaimed) {
        claimed = true;
        break;
      }
      wait_turn(turn);
      if (turn % 256 != 255 ||
          std::chrono::duration<double>(Clock::now() - idle_since).count() < kSpinSeconds)
        continue;
      int expected = kFree;
      if (state.compare_exchange_strong(expected, kAsleep, std::memory_order_acq_rel)) {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return retired_.load() || state.load() != kAsleep; });
      }
      claimed = state.load(std::memory_order_acquire) == kClaimed;
      break;
    }
    if (claimed) {
      work(member);
      state.store(kFree, std::memory_order_release);  // before busy_: run() may claim it next
      busy_.fetch_sub(1, std::memory_order_acq_rel);
    }
    if (retired_.load()) {
      state.store(kEmpty);
      return true;
    }
  }
}

void TeamBoard::post(std::shared_ptr<SpinTeam> team) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    teams_.push_back(std::move(team));
  }
  if (on_post_) on_post_();
}

void TeamBoard::withdraw(const SpinTeam* team) {
  const std::lock_guard<std::mutex> lock(mutex_);
  teams_.erase(std::remove_if(teams_.begin(), teams_.end(),
                              [&](const std::shared_ptr<SpinTeam>& t) { return t.get() == team; }),
               teams_.end());
}

std::shared_ptr<SpinTeam> TeamBoard::pick() {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (auto t = teams_.rbegin(); t != teams_.rend(); ++t)
    if (!(*t)->retired()) return *t;
  return nullptr;
}

}  // namespace specsimp::detail
