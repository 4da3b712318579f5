// SPDX-License-Identifier: GPL-3.0-or-later
// SimplifyOptions::progress (issue 16 item 6, issue 17 item 3): every method reports its
// phases in order from the calling thread, with a share done that never goes back and
// ends at 1; returning false (or throwing) cancels the run, which then throws Cancelled
// (or the callback's exception) and calls back no more. Reporting changes no output.
#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/operators.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "test_meshes.h"

using namespace specsimp;

namespace {

/// Every report of a run, checked as it arrives.
struct Recorder {
  std::vector<SimplifyProgress> reports;
  bool other_thread = false;
  std::thread::id caller = std::this_thread::get_id();

  std::function<bool(const SimplifyProgress&)> callback() {
    return [this](const SimplifyProgress& p) {
      other_thread |= std::this_thread::get_id() != caller;
      reports.push_back(p);
      return true;
    };
  }
};

void expect_well_formed(const Recorder& r, Index start, Index target) {
  ASSERT_GE(r.reports.size(), 2u);
  EXPECT_FALSE(r.other_thread);
  EXPECT_EQ(r.reports.front().phase, SimplifyPhase::Preparing);
  EXPECT_EQ(r.reports.front().vertices, start);
  EXPECT_EQ(r.reports.back().phase, SimplifyPhase::Finishing);
  EXPECT_EQ(r.reports.back().fraction, 1.0);
  EXPECT_EQ(r.reports.back().vertices, target);
  for (size_t i = 0; i < r.reports.size(); ++i) {
    const SimplifyProgress& p = r.reports[i];
    EXPECT_EQ(p.target, target);
    EXPECT_GE(p.fraction, 0.0);
    EXPECT_LE(p.fraction, 1.0);
    EXPECT_GE(p.seconds_elapsed, 0.0);
    if (i == 0) continue;
    const SimplifyProgress& q = r.reports[i - 1];
    EXPECT_GE(p.fraction, q.fraction) << i;
    EXPECT_LE(p.vertices, q.vertices) << i;
    EXPECT_GE(p.seconds_elapsed, q.seconds_elapsed) << i;
    // Phases go forward, except that each level partitions and then collapses again.
    const bool back_to_partitioning =
        p.phase == SimplifyPhase::Partitioning && q.phase == SimplifyPhase::Collapsing;
    EXPECT_TRUE(static_cast<int>(p.phase) >= static_cast<int>(q.phase) || back_to_partitioning)
        << phase_name(q.phase) << " then " << phase_name(p.phase);
  }
}

SimplifyOptions to(Index target, SimplifyMethod method) {
  SimplifyOptions o;
  o.method = method;
  o.target_vertices = target;
  o.threads = 2;
  return o;
}

}  // namespace

TEST(Progress, PhaseNames) {
  EXPECT_STREQ(phase_name(SimplifyPhase::Preparing), "preparing");
  EXPECT_STREQ(phase_name(SimplifyPhase::GlobalStage), "global stage");
  EXPECT_STREQ(phase_name(SimplifyPhase::Finishing), "finishing");
}

// Four partitions (so several levels and the global stage), reported in order.
TEST(Progress, FastEngineReportsEveryPhaseInOrder) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions o = to(300, SimplifyMethod::Fast);
  o.partitions = 4;
  o.progress_seconds = 0.01;
  Recorder rec;
  o.progress = rec.callback();
  const SimplifyResult r = simplify(bunny, o);
  ASSERT_TRUE(r.reached_target) << r.message;
  expect_well_formed(rec, bunny.num_vertices(), 300);
  auto has = [&](SimplifyPhase phase) {
    return std::any_of(rec.reports.begin(), rec.reports.end(),
                       [&](const SimplifyProgress& p) { return p.phase == phase; });
  };
  EXPECT_TRUE(has(SimplifyPhase::Partitioning));
  EXPECT_TRUE(has(SimplifyPhase::Collapsing));
  EXPECT_TRUE(has(SimplifyPhase::GlobalStage));
  for (const SimplifyProgress& p : rec.reports)
    if (p.phase == SimplifyPhase::GlobalStage) EXPECT_EQ(p.level + 1, p.levels);
  // Reporting changes nothing.
  SimplifyOptions quiet = o;
  quiet.progress = nullptr;
  const SimplifyResult q = simplify(bunny, quiet);
  EXPECT_EQ(q.mesh.V, r.mesh.V);
  EXPECT_EQ(q.mesh.F, r.mesh.F);
}

TEST(Progress, BaselinesReportStartAndEnd) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  for (SimplifyMethod m : {SimplifyMethod::Qem, SimplifyMethod::Uniform, SimplifyMethod::Lowpass}) {
    SimplifyOptions o = to(600, m);
    Recorder rec;
    o.progress = rec.callback();
    const SimplifyResult r = simplify(bunny, o);
    ASSERT_TRUE(r.reached_target) << method_name(m) << ": " << r.message;
    expect_well_formed(rec, bunny.num_vertices(), 600);
  }
}

// The exact engine scores every edge with an eigensolve, so one partition of a few
// hundred vertices runs for minutes: it reports while a batch runs, from the calling
// thread, with an estimate of the time left once a sweep is done.
TEST(Progress, ExactEngineReportsWhileABatchRunsWithAnEstimate) {
  const Mesh sphere = test::icosphere(2);  // 162 vertices
  SimplifyOptions o = to(120, SimplifyMethod::Exact);
  o.partitions = 1;
  o.k = 4;
  o.progress_seconds = 0.02;
  Recorder rec;
  o.progress = rec.callback();
  const SimplifyResult r = simplify(sphere, o);
  ASSERT_TRUE(r.reached_target) << r.message;
  expect_well_formed(rec, sphere.num_vertices(), 120);
  std::vector<SimplifyProgress> collapsing;
  for (const SimplifyProgress& p : rec.reports)
    if (p.phase == SimplifyPhase::Collapsing) collapsing.push_back(p);
  EXPECT_GT(collapsing.size(), 2u);  // more than once per batch (there is one batch)
  // Known from the first sweep on (its accuracy against the clock is not asserted: tests
  // do not depend on timings; on icosphere(2) the first estimate was within 2x).
  const auto first = std::find_if(collapsing.begin(), collapsing.end(),
                                  [](const SimplifyProgress& p) { return p.seconds_left >= 0; });
  ASSERT_NE(first, collapsing.end());
  EXPECT_LT(first->vertices, sphere.num_vertices());
  EXPECT_GT(first->vertices, 130);  // early: within the first quarter of the collapses
  EXPECT_TRUE(std::isfinite(first->seconds_left));
  // The model's remaining work goes to zero with the collapses left.
  EXPECT_LE(collapsing.back().seconds_left, first->seconds_left);
  EXPECT_NEAR(collapsing.back().seconds_left, 0.0, 0.25 * r.seconds_total);
  EXPECT_EQ(rec.reports.back().seconds_left, 0.0);
}

// Cancelled at the third report of collapses (while they run: the exact engine reports
// every progress_seconds during its first sweep, the baselines between collapses):
// Cancelled is thrown and the callback is not called again. The exact engine's run here
// takes hours uncancelled (one partition of 3,485 vertices), so a cancellation that did
// not stop it within its sweep would end at the test's timeout.
TEST(Progress, ReturningFalseCancelsEveryMethod) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  for (SimplifyMethod m : {SimplifyMethod::Fast, SimplifyMethod::Exact, SimplifyMethod::Qem,
                           SimplifyMethod::Uniform, SimplifyMethod::Lowpass}) {
    SimplifyOptions o = to(100, m);
    if (m == SimplifyMethod::Exact) o.partitions = 1;
    o.progress_seconds = 0.01;
    int calls = 0, collapsing = 0, calls_at_cancel = -1;
    o.progress = [&](const SimplifyProgress& p) {
      ++calls;
      if (p.phase == SimplifyPhase::Collapsing && ++collapsing == 3) calls_at_cancel = calls;
      return collapsing < 3;
    };
    EXPECT_THROW(simplify(bunny, o), Cancelled) << method_name(m);
    EXPECT_EQ(calls, calls_at_cancel) << method_name(m);
  }
}

// A partitioned run cancelled at different moments: pieces stop (or their eigensolve
// throws Cancelled) while the other thread helps a running piece or waits for one. A
// helper left waiting for a piece nobody will start would hang here until the test's
// timeout.
TEST(Progress, CancellingWhileThreadsHelpReturns) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  for (int at = 1; at <= 6; ++at) {
    SimplifyOptions o = to(300, SimplifyMethod::Fast);
    o.partitions = 6;
    o.threads = 2;
    o.progress_seconds = 0.002;
    int collapsing = 0;
    o.progress = [&](const SimplifyProgress& p) {
      return !(p.phase == SimplifyPhase::Collapsing && ++collapsing >= at);
    };
    EXPECT_THROW(simplify(bunny, o), Cancelled) << "cancelled at report " << at;
  }
}

TEST(Progress, ACallbackExceptionCancelsAndIsRethrown) {
  struct Stop {};
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  for (SimplifyMethod m : {SimplifyMethod::Fast, SimplifyMethod::Qem}) {
    SimplifyOptions o = to(300, m);
    o.progress_seconds = 0.0;
    std::vector<SimplifyPhase> phases;
    o.progress = [&](const SimplifyProgress& p) -> bool {
      phases.push_back(p.phase);
      if (p.phase == SimplifyPhase::Collapsing) throw Stop{};
      return true;
    };
    EXPECT_THROW(simplify(bunny, o), Stop) << method_name(m);
    // It threw at the first report of collapses: nothing was reported after it.
    ASSERT_FALSE(phases.empty());
    EXPECT_EQ(phases.front(), SimplifyPhase::Preparing);
    EXPECT_EQ(phases.back(), SimplifyPhase::Collapsing);
    EXPECT_EQ(std::count(phases.begin(), phases.end(), SimplifyPhase::Collapsing), 1);
  }
}

// A large partition's eigensolve (seconds at 10^5 vertices) is cut short too: the
// solver checks the stop flag before each factorization and Lanczos step.
TEST(Progress, AStopFlagCancelsAnEigensolve) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  const auto L = cotan_laplacian(bunny);
  const Eigen::VectorXd M = barycentric_mass(bunny);
  std::atomic<bool> stop{true};
  EigenSolverOptions o;
  o.stop = &stop;
  EXPECT_THROW(generalized_eigs(L, M, 10, o), Cancelled);
  stop = false;
  EXPECT_EQ(generalized_eigs(L, M, 10, o).values.size(), 10);
}
