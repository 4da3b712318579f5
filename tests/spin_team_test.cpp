// SPDX-License-Identifier: GPL-3.0-or-later
// The helpers of a running partition (src/simplify/fast/spin_team.h): every index runs
// once whoever helps, errors reach the owner, a closed team sends its helpers away.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "../src/simplify/fast/spin_team.h"

namespace specsimp::detail {
namespace {

/// Serves `team` on `count` threads until it is closed; joined by the destructor.
class Helpers {
 public:
  Helpers(SpinTeam& team, int count, std::atomic<int>& served) {
    for (int i = 0; i < count; ++i)
      threads_.emplace_back([&team, &served] {
        if (team.serve()) ++served;
      });
  }
  ~Helpers() {
    for (std::thread& t : threads_) t.join();
  }

 private:
  std::vector<std::thread> threads_;
};

/// Runs a loop whose every index records which member ran it.
std::vector<int> run_loop(SpinTeam& team, size_t n) {
  std::vector<int> member_of(n, -1);
  std::vector<std::atomic<int>> calls(n);
  team.run(n, [&](size_t i, int member) {
    ++calls[i];
    member_of[i] = member;
    volatile double x = 0;  // a few microseconds each, like an estimate
    for (int j = 0; j < 2000; ++j) x = x + j;
  });
  for (size_t i = 0; i < n; ++i) EXPECT_EQ(calls[i].load(), 1) << "index " << i;
  return member_of;
}

TEST(SpinTeam, WithoutHelpersTheOwnerRunsEveryIndex) {
  SpinTeam team(2);
  for (int member : run_loop(team, 100)) EXPECT_EQ(member, 0);
  team.run(0, [](size_t, int) { ADD_FAILURE() << "an empty loop ran"; });
}

TEST(SpinTeam, HelpersRunIndicesOnceEachAndLeaveWhenClosed) {
  SpinTeam team(2);
  std::atomic<int> served{0};
  {
    Helpers helpers(team, 2, served);
    while (team.helpers() < 2) std::this_thread::yield();  // both serve: both join the loop
    // The owner's first index waits until a helper has run one, so the helpers must
    // take indices (whatever the machine's load) and each index still runs once.
    std::atomic<bool> helper_ran{false}, owner_waited{false};
    std::vector<std::atomic<int>> calls(64);
    team.run(calls.size(), [&](size_t i, int member) {
      ++calls[i];
      EXPECT_LT(member, team.size());
      if (member > 0) helper_ran = true;
      if (member == 0 && !owner_waited.exchange(true)) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
        while (!helper_ran && std::chrono::steady_clock::now() < until) std::this_thread::yield();
      }
    });
    EXPECT_TRUE(helper_ran) << "no helper ran an index in 30 s";
    for (size_t i = 0; i < calls.size(); ++i) EXPECT_EQ(calls[i].load(), 1) << "index " << i;
    for (int loop = 0; loop < 200; ++loop) run_loop(team, 64);
    // Loops a helper sleeps through (it sleeps after SpinTeam::kSpinSeconds idle) still
    // run every index once.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    run_loop(team, 64);
    team.close();
  }
  EXPECT_EQ(served.load(), 2);
  EXPECT_TRUE(team.closed());
  EXPECT_FALSE(team.serve());  // closed: no more helpers
  for (int member : run_loop(team, 10)) EXPECT_EQ(member, 0);  // the owner alone
}

TEST(SpinTeam, TheOwnerCannotServeItsOwnTeam) {
  SpinTeam team(1);
  EXPECT_FALSE(team.serve());  // would wait for itself
  for (int member : run_loop(team, 10)) EXPECT_EQ(member, 0);
}

TEST(SpinTeam, MoreHelpersThanSlotsAreTurnedAway) {
  SpinTeam team(1);
  std::atomic<int> served{0};
  {
    Helpers helpers(team, 3, served);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    for (int loop = 0; loop < 50; ++loop)
      for (int member : run_loop(team, 32)) EXPECT_LE(member, 1);
    team.close();
  }
  EXPECT_EQ(served.load(), 1);
}

// A helper that keeps the owner waiting (here: its index sleeps, as if other processes
// had taken its core) gets the team to send its helpers away; the owner goes on alone.
TEST(SpinTeam, HelpersThatKeepTheOwnerWaitingAreSentAway) {
  SpinTeam team(1);
  std::atomic<int> served{0};
  Helpers helpers(team, 1, served);
  int loops = 0;
  for (; loops < 20 && !team.retired(); ++loops) {
    while (team.helpers() == 0 && !team.retired()) std::this_thread::yield();
    std::atomic<bool> helper_started{false}, owner_done{false};
    team.run(2, [&](size_t, int member) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
      if (member > 0) {
        // Sleep only once the owner's index is over, and 50 times the slow wait: the
        // owner then waits for it even when the machine is oversubscribed and the
        // owner's thread loses its core for a while (CI runs tests side by side).
        helper_started = true;
        while (!owner_done && std::chrono::steady_clock::now() < until) std::this_thread::yield();
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      } else {  // the owner's index: wait until the helper has taken the other
        while (!helper_started && std::chrono::steady_clock::now() < until)
          std::this_thread::yield();
        owner_done = true;
      }
    });
  }
  EXPECT_TRUE(team.retired()) << "after " << loops << " slow loops";
  EXPECT_LE(loops, 5);  // the third slow loop retires it (3 x 50 > 3 + 100)
  for (int member : run_loop(team, 20)) EXPECT_EQ(member, 0);
  // The helper leaves serve() by itself.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (team.helpers() > 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::yield();
  EXPECT_EQ(team.helpers(), 0);
  EXPECT_FALSE(team.closed());
  team.close();  // joins below in any case
}

TEST(SpinTeam, AnExceptionReachesTheOwnerAfterTheLoop) {
  SpinTeam team(1);
  std::atomic<int> served{0};
  Helpers helpers(team, 1, served);
  std::atomic<int> ran{0};
  EXPECT_THROW(team.run(200,
                        [&](size_t i, int) {
                          ++ran;
                          if (i == 7) throw std::runtime_error("estimate failed");
                        }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 200);  // the other indices still ran
  run_loop(team, 50);          // and the team goes on
  team.close();
}

TEST(TeamBoard, PicksTheLatestTeamUntilWithdrawn) {
  TeamBoard board;
  EXPECT_EQ(board.pick(), nullptr);
  auto a = std::make_shared<SpinTeam>(1), b = std::make_shared<SpinTeam>(1);
  board.post(a);
  board.post(b);
  EXPECT_EQ(board.pick(), b);
  board.withdraw(b.get());
  EXPECT_EQ(board.pick(), a);
  board.withdraw(a.get());
  EXPECT_EQ(board.pick(), nullptr);
  board.post(a);
  board.post(b);
  b->close();  // takes no helpers any more
  EXPECT_EQ(board.pick(), a);
}

}  // namespace
}  // namespace specsimp::detail
