// Issue 12 item 7: valid but adversarial meshes, whose vertices of very high valence
// made the default engine quadratic (or worse) in the valence.
#include <specsimp/edit_mesh.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "test_meshes.h"

using namespace specsimp;

namespace {

/// Two apexes joined to one ring of `ring` vertices: closed, genus 0; the apexes have
/// valence `ring`.
Mesh bicone(int ring) {
  Mesh m;
  m.V.resize(ring + 2, 3);
  m.V.row(0) << 0, 0, 1;
  m.V.row(1) << 0, 0, -1;
  for (int i = 0; i < ring; ++i) {
    const double a = 2.0 * M_PI * i / ring;
    m.V.row(i + 2) << std::cos(a), std::sin(a), 0;
  }
  m.F.resize(2 * ring, 3);
  for (int i = 0; i < ring; ++i) {
    const int a = i + 2, b = (i + 1) % ring + 2;
    m.F.row(2 * i) << 0, a, b;
    m.F.row(2 * i + 1) << 1, b, a;
  }
  return m;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// Halves `mesh` with the default engine, once with one thread and once with two:
/// the same valid output both times, within `max_seconds` each.
void expect_fast_halving(const Mesh& mesh, double max_seconds) {
  SimplifyOptions o;
  o.ratio = 0.5;
  SimplifyResult runs[2];
  for (int threads : {1, 2}) {
    o.threads = threads;
    const auto t0 = std::chrono::steady_clock::now();
    runs[threads - 1] = simplify(mesh, o);
    EXPECT_LT(seconds_since(t0), max_seconds) << threads << " thread(s)";
  }
  const SimplifyResult& r = runs[0];
  ASSERT_TRUE(r.reached_target) << r.message;
  EXPECT_EQ(r.mesh.V, runs[1].mesh.V);
  EXPECT_EQ(r.mesh.F, runs[1].mesh.F);
  EditMesh check(r.mesh);
  std::string why;
  EXPECT_TRUE(check.validate(&why)) << why;
  EXPECT_EQ(test::count_folded_faces(mesh, r.mesh), 0);
}

// Valence 2,000 took hours before (valence 500: 120 s); now about a second. The bound
// leaves room for a loaded machine.
constexpr int kValence = 2000;
constexpr double kMaxSeconds = 20.0;

}  // namespace

TEST(SimplifyHighValence, FanDiskIsFast) {
  expect_fast_halving(test::vertex_onering(kValence), kMaxSeconds);
}

TEST(SimplifyHighValence, BiconeIsFast) {
  const Mesh m = bicone(kValence);
  expect_fast_halving(m, kMaxSeconds);
}

// The exact engine scores every edge with an eigensolve, so one partition of a few
// hundred vertices runs for minutes: it reports progress while a batch runs, from the
// calling thread, and an estimate of the time left once a sweep is done.
TEST(SimplifyExact, ReportsProgressAndEstimateWhileABatchRuns) {
  const Mesh sphere = test::icosphere(2);  // 162 vertices
  SimplifyOptions o;
  o.method = SimplifyMethod::Exact;
  o.partitions = 1;
  o.k = 4;
  o.target_vertices = 120;
  o.threads = 2;
  o.progress_seconds = 0.02;
  const std::thread::id caller = std::this_thread::get_id();
  int progress_calls = 0;
  bool other_thread = false;
  Index last = sphere.num_vertices() + 1;
  o.progress = [&](Index current, Index target) {
    ++progress_calls;
    other_thread |= std::this_thread::get_id() != caller;
    EXPECT_LE(current, last);  // never goes back
    EXPECT_EQ(target, 120);
    last = current;
  };
  std::vector<ProgressEstimate> estimates;
  o.estimate = [&](const ProgressEstimate& e) {
    other_thread |= std::this_thread::get_id() != caller;
    estimates.push_back(e);
  };
  const auto t0 = std::chrono::steady_clock::now();
  const SimplifyResult r = simplify(sphere, o);
  const double total = seconds_since(t0);
  ASSERT_TRUE(r.reached_target) << r.message;
  EXPECT_FALSE(other_thread);
  EXPECT_GT(progress_calls, 2);  // more than once per batch (there is one batch)
  // Known from the first sweep on, and not far off: the first estimate of the total
  // against the measured total (the model is rough; a loaded machine skews it).
  const auto first = std::find_if(estimates.begin(), estimates.end(),
                                  [](const ProgressEstimate& e) { return e.seconds_left >= 0; });
  ASSERT_NE(first, estimates.end());
  EXPECT_LT(first->current, sphere.num_vertices());
  EXPECT_GT(first->current, 130);  // early: within the first quarter of the collapses
  const double predicted = first->seconds_elapsed + first->seconds_left;
  EXPECT_GT(predicted, total / 4) << total;
  EXPECT_LT(predicted, total * 4) << total;
  EXPECT_NEAR(estimates.back().seconds_left, 0.0, 0.25 * total);
  // Reporting changes nothing.
  SimplifyOptions quiet = o;
  quiet.progress = nullptr;
  quiet.estimate = nullptr;
  const SimplifyResult q = simplify(sphere, quiet);
  EXPECT_EQ(q.mesh.V, r.mesh.V);
  EXPECT_EQ(q.mesh.F, r.mesh.F);
}
