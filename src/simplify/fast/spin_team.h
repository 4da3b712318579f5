// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the fast engine: the threads of a pass that have no piece left help the
// pieces still running (the fast engine's parallel estimates). A commit's re-estimates
// are a loop of a fraction of a millisecond; a task pool's worker sleeps between two
// commits, and waking it takes about as long as the loop (through TBB they gave no
// shorter wall time; bench/results/speed.md). A helper here waits spinning for up to
// kSpinSeconds after its last loop, then sleeps until the next one.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace specsimp::detail {

/// One turn of a wait for another thread: a pause instruction for the first
/// SpinTeam::kPauses turns, then the core is yielded.
void wait_turn(int turn);

/// One piece's team: its own thread (member 0, which makes it and calls run()) and
/// up to `capacity` helpers, threads that come and serve() it while it runs.
class SpinTeam {
 public:
  /// A helper spins this long after its last loop before it sleeps (a refresh's
  /// eigensolve, tens of milliseconds, puts it to sleep; the gap between two commits
  /// does not).
  static constexpr double kSpinSeconds = 2e-3;
  /// Waits start with this many pause instructions (tens of microseconds), then yield
  /// the core at every turn, so that an oversubscribed machine loses little to them.
  static constexpr int kPauses = 1000;
  /// A loop whose helpers kept the owner waiting this long after its own share is slow:
  /// on an idle machine the wait is one estimate's time (microseconds); a helper that
  /// lost its core to other processes keeps it waiting for a time slice.
  static constexpr double kSlowWaitSeconds = 1e-3;

  explicit SpinTeam(int capacity);
  /// Closes the team (close()).
  ~SpinTeam();
  SpinTeam(const SpinTeam&) = delete;
  SpinTeam& operator=(const SpinTeam&) = delete;

  /// Members: the owner (0) and the helper slots (1 ... capacity).
  int size() const { return static_cast<int>(state_.size()) + 1; }
  /// Helpers serving now (a snapshot: one may come or go at any time).
  int helpers() const;
  /// True once the team has sent its helpers away for good: more than one loop in 50
  /// was slow (kSlowWaitSeconds), so the machine is oversubscribed (other processes on
  /// the cores) and waiting for helpers costs more than they give. The owner then runs
  /// alone, as with one thread.
  bool retired() const { return retired_.load(); }

  /// Calls body(i, member) for every i in [0, n), each i once, on the owner and the
  /// helpers serving now, and returns when all are done (the first exception is
  /// rethrown). Which member runs which i varies: body must write only what i and
  /// member own, so that the result does not depend on who helped.
  void run(size_t n, const std::function<void(size_t, int)>& body);

  /// Called by a helper thread: takes a free slot and serves run()'s loops until the
  /// team is closed. False at once when no slot is free, the team is closed, or the
  /// caller is the owner (a task scheduler may hand the owner, waiting inside its own
  /// work, a helper's task: serving its own team there would never return).
  bool serve();
  /// Sends the helpers away and waits until they have left serve(). Only the owner.
  void close();
  bool closed() const { return quit_.load(); }

 private:
  /// A helper slot: empty, waiting spinning (free), taken into run()'s loop (claimed)
  /// or asleep. Only free and sleeping helpers join a loop.
  enum State : int { kEmpty, kFree, kClaimed, kAsleep };

  void work(int member);
  void retire();

  std::vector<std::atomic<int>> state_;  ///< per helper slot (member - 1)
  std::atomic<int> serving_{0};          ///< helpers inside serve()
  std::atomic<int> busy_{0};             ///< claimed helpers still in the current loop
  std::atomic<size_t> next_{0};          ///< next index to take
  std::atomic<bool> quit_{false};
  std::atomic<bool> retired_{false};
  long loops_ = 0, slow_loops_ = 0;  ///< run()'s loops with helpers, and the slow ones
  const std::thread::id owner_;  ///< the thread that made the team (member 0)
  size_t n_ = 0;
  const std::function<void(size_t, int)>* body_ = nullptr;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::mutex error_mutex_;
  std::exception_ptr error_;
};

/// The teams of a pass's running pieces, for the pass's threads that have no piece left
/// to start.
class TeamBoard {
 public:
  /// `on_post` is called after each post() (without the board's lock held), so that the
  /// pass's idle threads can wait for a team rather than poll.
  explicit TeamBoard(std::function<void()> on_post = {}) : on_post_(std::move(on_post)) {}
  void post(std::shared_ptr<SpinTeam> team);
  void withdraw(const SpinTeam* team);
  /// The most recently posted team that takes helpers (it has the most work left), null
  /// when none.
  std::shared_ptr<SpinTeam> pick();

 private:
  std::function<void()> on_post_;
  std::mutex mutex_;
  std::vector<std::shared_ptr<SpinTeam>> teams_;
};

}  // namespace specsimp::detail
