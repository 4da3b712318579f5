// SPDX-License-Identifier: GPL-3.0-or-later
// The fast engine's passes (piece_engine.h): the pieces of a pass take turns on the
// run's threads, each running until its next refresh (FastRun::yield_at_refresh) and
// going to the back of the queue, so that no thread is left with a whole piece at the
// end while the others idle; a thread with no piece left to start helps a running
// piece with its estimates (spin_team.h), so a lone piece (one partition, the global
// stage, the last of an odd count) is not left to one core. The same collapses either
// way and for any thread count.
#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "../component_budget.h"
#include "../piece_engine.h"
#include "../quadrics.h"
#include "fast_piece.h"
#include "spin_team.h"

namespace specsimp::detail {
namespace {

class FastEngine final : public PieceEngine {
 public:
  FastEngine(const Mesh& input, const SimplifyPlan& plan, const SimplifyOptions& options)
      : threads_(std::max(plan.threads, 1)), scale_invariant_(options.fast.scale_invariant) {
    // The quadrics when a level weighs them (PlannedLevel::geometric_weight; the
    // whole-mesh level and the final stage after it may weigh them otherwise).
    double weight = 0.0;
    for (const PlannedLevel& l : plan.levels) weight = std::max(weight, l.geometric_weight);
    if (weight > 0.0) quadrics_ = QuadricField(input, weight);
  }

  bool interior_passes() const override { return true; }
  bool per_piece_k() const override { return true; }

  void start_level(const LevelStart& level) override {
    states_.assign(static_cast<size_t>(level.pieces), FastPieceState{});
    level_quadrics_ = level.geometric_weight > 0.0 && !quadrics_.empty();
    if (level_quadrics_) quadrics_.set_weight(level.geometric_weight);
  }

  void run_pass(const PiecePass& pass) override;

  /// Several components and the scale-invariant key: each component's area share back
  /// to its input share (keep_area_shares()).
  void finish(EditMesh& mesh, const std::vector<Index>& component,
              const std::vector<double>& component_area) override {
    if (scale_invariant_ && component_area.size() > 1)
      keep_area_shares(mesh, component, component_area);
  }

 private:
  const int threads_;
  const bool scale_invariant_;
  QuadricField quadrics_;
  bool level_quadrics_ = false;  ///< the level weighs the quadrics (LevelStart::geometric_weight)
  std::vector<FastPieceState> states_;  ///< per piece of the level
};

void FastEngine::run_pass(const PiecePass& pass) {
  if (pass.pieces.empty()) return;
  FastRun how;
  how.interior_only = pass.interior_only;
  // Turns count collapses across refreshes with rescore_every: not with it.
  how.yield_at_refresh = pass.pieces.size() > 1 && pass.options.fast.take_turns &&
                         pass.options.fast.rescore_every <= 0;
  if (level_quadrics_) how.quadrics = &quadrics_;
  const bool helping = threads_ > 1;

  // The pieces waiting for a thread, in turn order; the threads wait on `changed` for a
  // piece to start, a team to help (the board) or the end of the pass.
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<PieceWork*> queue(pass.pieces.begin(), pass.pieces.end());
  size_t unfinished = pass.pieces.size();
  std::exception_ptr error;  // a piece threw: start no other, stop helping
  TeamBoard board([&] {
    { const std::lock_guard<std::mutex> lock(mutex); }
    changed.notify_all();
  });
  if (helping) {
    how.board = &board;
    how.team_capacity = threads_ - 1;
  }

  auto worker = [&] {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      std::shared_ptr<SpinTeam> team;
      changed.wait(lock, [&] {
        if (error || unfinished == 0 || !queue.empty()) return true;
        return helping && (team = board.pick()) != nullptr;
      });
      if (error || unfinished == 0) return;
      if (queue.empty()) {  // a team to help until it closes (its piece ends or yields)
        lock.unlock();
        team->serve();
        team.reset();
        lock.lock();
        continue;
      }
      PieceWork* w = queue.front();
      queue.pop_front();
      lock.unlock();
      bool yielded = false;
      try {
        yielded = run_fast_piece(pass.mesh, pass.tracker, pass.labels, pass.options, *w,
                                 states_[static_cast<size_t>(w->id)], how);
      } catch (...) {
        lock.lock();
        if (!error) error = std::current_exception();
        changed.notify_all();
        return;
      }
      lock.lock();
      if (yielded)
        queue.push_back(w);
      else
        --unfinished;
      changed.notify_all();
    }
  };
  std::vector<std::thread> others;
  others.reserve(static_cast<size_t>(threads_ - 1));
  for (int t = 1; t < threads_; ++t) others.emplace_back(worker);
  worker();
  for (std::thread& t : others) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

std::unique_ptr<PieceEngine> make_fast_engine(const Mesh& input, const SimplifyPlan& plan,
                                              const SimplifyOptions& options) {
  return std::make_unique<FastEngine>(input, plan, options);
}

}  // namespace specsimp::detail
