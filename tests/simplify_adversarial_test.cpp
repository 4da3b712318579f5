// SPDX-License-Identifier: GPL-3.0-or-later
// Issue 12, valid but adversarial inputs.
// Item 7: vertices of very high valence made the default engine quadratic (or worse)
// in the valence; the exact engine ran for minutes without a word.
// Item 8 (and issue 15 item 3): a mesh of several components spreads its vertex
// budget over them by their share of the area (of the spectrum, by Weyl's law):
// identical components end alike, none vanishes, a tiny one is not over-refined.
#include <specsimp/edit_mesh.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/simplify.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "../src/simplify/component_budget.h"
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

// Valence 2,000 took hours before (valence 500: 120 s); now about a second. Tests do not
// assert on timings: a return of the quadratic cost exceeds the 600 s test timeout
// (tests/CMakeLists.txt), and bench/adversarial_meshes.py measures it.
constexpr int kValence = 2000;

/// Simplifies with 1 and 2 threads: the same valid output, with no folds. Returns the
/// one-thread result.
SimplifyResult simplify_checked(const Mesh& mesh, SimplifyOptions o) {
  SimplifyResult runs[2];
  for (int threads : {1, 2}) {
    o.threads = threads;
    runs[threads - 1] = simplify(mesh, o);
  }
  const SimplifyResult& r = runs[0];
  EXPECT_TRUE(r.reached_target) << r.message;
  EXPECT_EQ(r.mesh.V, runs[1].mesh.V);
  EXPECT_EQ(r.mesh.F, runs[1].mesh.F);
  EditMesh check(r.mesh);
  std::string why;
  EXPECT_TRUE(check.validate(&why)) << why;
  EXPECT_EQ(test::count_folded_faces(mesh, r.mesh), 0);
  return runs[0];
}

/// `a` and a copy of `b` scaled by `scale` and moved 3 units along x, one mesh.
Mesh two_components(const Mesh& a, const Mesh& b, double scale) {
  Mesh m;
  m.V.resize(a.num_vertices() + b.num_vertices(), 3);
  m.F.resize(a.num_faces() + b.num_faces(), 3);
  m.V.topRows(a.num_vertices()) = a.V;
  m.V.bottomRows(b.num_vertices()) = scale * b.V;
  m.V.bottomRows(b.num_vertices()).col(0).array() += 3.0;
  m.F.topRows(a.num_faces()) = a.F;
  m.F.bottomRows(b.num_faces()) = b.F.array() + a.num_vertices();
  return m;
}

/// Vertices per component of simplify_checked's output, in the order of the input's
/// components (the output keeps the vertex order).
std::vector<Index> simplify_components(const Mesh& mesh, const SimplifyOptions& o) {
  Index count = 0;
  const std::vector<Index> label = component_labels(simplify_checked(mesh, o).mesh, &count);
  std::vector<Index> per(static_cast<size_t>(count), 0);
  for (Index c : label) ++per[c];
  return per;
}

}  // namespace

/// The exact engine on one partition.
SimplifyOptions exact_one_partition(int k, Index target) {
  SimplifyOptions o;
  o.method = SimplifyMethod::Exact;
  o.partitions = 1;
  o.k = k;
  o.target_vertices = target;
  return o;
}

SimplifyOptions halving() {
  SimplifyOptions o;
  o.ratio = 0.5;
  return o;
}

TEST(SimplifyHighValence, FanDiskIsFast) {
  simplify_checked(test::vertex_onering(kValence), halving());
}

TEST(SimplifyHighValence, BiconeIsFast) { simplify_checked(bicone(kValence), halving()); }

// Before: 60 + 4 (one sphere a tetrahedron).
// The library computes at a power-of-two scale of its own (scale_exponent()): the same
// mesh in any unit gives the same output, scaled alike, and the same P. Outside about
// [2^-20, 2^30] absolute thresholds changed the collapses (L_evd 8x worse at 2^-25), and
// beyond [1e-80, 1e77] squared areas under- or overflowed.
TEST(SimplifyUnits, OutputDoesNotDependOnThePowerOfTwoScale) {
  const Mesh sphere = test::icosphere(3);
  SimplifyOptions o;
  o.target_vertices = 200;
  o.threads = 1;
  const SimplifyResult reference = simplify(sphere, o);
  ASSERT_TRUE(reference.reached_target);
  for (const int e : {-900, -200, -25, 40, 300, 900}) {
    Mesh scaled = sphere;
    scale_by_power_of_two(scaled, e);
    SCOPED_TRACE("scale 2^" + std::to_string(e));
    SimplifyResult r;
    ASSERT_NO_THROW(r = simplify(scaled, o));
    scale_by_power_of_two(r.mesh, -e);
    EXPECT_EQ(r.mesh.V, reference.mesh.V);
    EXPECT_EQ(r.mesh.F, reference.mesh.F);
    EXPECT_EQ(Eigen::MatrixXd(r.P), Eigen::MatrixXd(reference.P));
  }
}

TEST(SimplifyUnits, ScaleExponentBringsTheExtentToOneTwo) {
  Mesh m = test::icosphere(1);  // extent 2 (radius 1)
  EXPECT_EQ(scale_exponent(m), -1);
  scale_by_power_of_two(m, -700);
  EXPECT_EQ(scale_exponent(m), 699);
  Mesh far = test::icosphere(1);  // radius 2^-300 at 1e10 from the origin
  scale_by_power_of_two(far, -300);
  far.V.col(0).array() += 1e10;
  const int e = scale_exponent(far);
  Mesh moved = far;
  scale_by_power_of_two(moved, e);
  EXPECT_LE(moved.V.cwiseAbs().maxCoeff(), std::ldexp(1.0, 200));  // positions stay in range
  EXPECT_EQ(scale_exponent(Mesh()), 0);
}

TEST(SimplifyComponents, TwoIdenticalSpheresEndAlike) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  SimplifyOptions o;
  o.ratio = 0.05;
  const std::vector<Index> per = simplify_components(two_components(sphere, sphere, 1.0), o);
  ASSERT_EQ(per.size(), 2u);
  EXPECT_LE(std::abs(per[0] - per[1]), 1) << per[0] << " + " << per[1];
}

// A sphere of a hundredth of the other's area holds a hundredth of its low spectrum:
// it keeps a few vertices (never vanishes), not half of them.
TEST(SimplifyComponents, TinyComponentIsKeptButNotOverRefined) {
  const Mesh sphere = read_mesh(test::data_path("sphere.obj"));
  SimplifyOptions o;
  o.ratio = 0.1;  // 128 vertices
  const std::vector<Index> per = simplify_components(two_components(sphere, sphere, 0.1), o);
  ASSERT_EQ(per.size(), 2u);
  EXPECT_GE(per[1], 4);
  EXPECT_LE(per[1], 8) << per[0] << " + " << per[1];
}

// The exact engine follows the same budgets (small spheres: an eigensolve per trial).
TEST(SimplifyComponents, ExactEngineSharesAlike) {
  const Mesh small = test::icosphere(1);  // 42 vertices
  const SimplifyOptions o = exact_one_partition(2, 24);
  const std::vector<Index> same = simplify_components(two_components(small, small, 1.0), o);
  ASSERT_EQ(same.size(), 2u);
  EXPECT_LE(std::abs(same[0] - same[1]), 1) << same[0] << " + " << same[1];
  const std::vector<Index> tiny = simplify_components(two_components(small, small, 0.1), o);
  ASSERT_EQ(tiny.size(), 2u);
  EXPECT_GE(tiny[1], 4);
  EXPECT_LE(tiny[1], 6) << tiny[0] << " + " << tiny[1];
}

// A fuzz finding (fuzz/corpus/fuzz_simplify/zero-area-components): after repair split a
// non-manifold vertex, components of zero area (coincident vertices) made a share
// 0 * inf, a NaN cast to a vertex count. Every count is now in range and they sum to the
// total whenever the components can hold it.
TEST(ComponentTargets, ZeroAreaComponentsGetTheMinimum) {
  const std::vector<double> area = {20.1876, 0.0, 1.91009, 0.0};  // the finding's
  const std::vector<Index> alive = {15, 12, 4, 3};
  const std::vector<Index> t = detail::component_targets(area, alive, 21);
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[1], 4);  // zero area: the minimum, not a NaN
  EXPECT_EQ(t[3], 3);  // zero area and fewer than the minimum: all it has
  EXPECT_EQ(t[0] + t[1] + t[2] + t[3], 21);
  for (size_t c = 0; c < t.size(); ++c) {
    EXPECT_GE(t[c], std::min<Index>(detail::kMinComponentVertices, alive[c]));
    EXPECT_LE(t[c], alive[c]);
  }
}

TEST(ComponentTargets, PositiveAreaComponentsTakeWhatZeroAreaOnesCannot) {
  // The areas alone would put 36 - 8 vertices on component 0, which holds 15.
  const std::vector<Index> t = detail::component_targets({5.0, 0.0, 0.0}, {15, 12, 12}, 36);
  EXPECT_EQ(t[0] + t[1] + t[2], 36);
  EXPECT_EQ(t[0], 15);
}

TEST(ComponentTargets, AllZeroOrNonFiniteAreasShareByVertexCount) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const std::vector<double>& area :
       {std::vector<double>{0.0, 0.0}, std::vector<double>{nan, 0.0},
                                          std::vector<double>{HUGE_VAL, HUGE_VAL}}) {
    const std::vector<Index> t = detail::component_targets(area, {30, 10}, 20);
    EXPECT_EQ(t[0], 15);
    EXPECT_EQ(t[1], 5);
  }
}

TEST(ComponentTargets, SharesFollowTheArea) {
  const std::vector<Index> t = detail::component_targets({3.0, 1.0}, {100, 100}, 40);
  EXPECT_EQ(t[0], 30);
  EXPECT_EQ(t[1], 10);
  // Far below the minima: each keeps its minimum.
  const std::vector<Index> low = detail::component_targets({3.0, 1.0}, {100, 100}, 2);
  EXPECT_EQ(low[0], 4);
  EXPECT_EQ(low[1], 4);
}
