// SPDX-License-Identifier: GPL-3.0-or-later
// The fast engine at the scale of the input's area (FastOptions::scale_invariant): the
// key compares spectra times the partition's area over its area at the reference;
// the components of a simplified mesh keep their shares of the area
// (detail::keep_area_shares); a piece that is a whole component tracks its share of the
// mesh's eigenvalues (LevelReport::partition_k), from the first level on.
#include <specsimp/edit_mesh.h>
#include <specsimp/eigen.h>
#include <specsimp/input_surface.h>
#include <specsimp/io.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>
#include <specsimp/simplify.h>
#include <specsimp/spectral_distance.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "../src/simplify/component_budget.h"
#include "../src/simplify/fast/marginal_cost.h"
#include "test_meshes.h"

namespace specsimp {
namespace {

/// Two meshes side by side as one (b's vertices after a's, moved by `offset`).
Mesh side_by_side(const Mesh& a, const Mesh& b, const Eigen::RowVector3d& offset) {
  Mesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V.rowwise() + offset;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, b.F.array() + static_cast<int>(a.V.rows());
  return m;
}

/// Area of each component (labels per vertex, n components) of m.
std::vector<double> component_areas(const Mesh& m, const std::vector<Index>& labels, size_t n) {
  std::vector<double> area(n, 0.0);
  const Eigen::VectorXd mass = barycentric_mass(m);
  for (Index v = 0; v < m.num_vertices(); ++v) area[static_cast<size_t>(labels[v])] += mass[v];
  return area;
}

TEST(ScaleInvariant, KeyComparesSpectraAtTheirScales) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.05);
  std::uniform_real_distribution<double> step(0.5, 3.0), scale(0.9, 1.1);
  const int k = 12;
  for (const SpectralCost cost : {SpectralCost::Levd, SpectralCost::L2}) {
    for (const double w : {0.0, 2.0}) {
      Eigen::VectorXd in(k), d(k);
      in[0] = 0.0;
      for (int i = 1; i < k; ++i) in[i] = in[i - 1] + step(rng);
      Eigen::VectorXd now = in;
      for (int i = 1; i < k; ++i) now[i] *= 1.0 + noise(rng);
      for (int i = 0; i < k; ++i) d[i] = i == 0 ? 0.0 : now[i] * noise(rng);
      const double s_now = scale(rng), s_after = scale(rng);
      detail::MarginalCost key(cost, in, now, 0, w);
      key.update(true, s_now);
      const Eigen::VectorXd after = now + d;
      const auto dist = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
        return cost == SpectralCost::Levd ? levd(a, b) : l2_distance(a, b);
      };
      const Eigen::VectorXd a = s_after * after, b = s_now * now;
      const double expected = dist(in, a) - dist(in, b) + w * dist(b, a);
      EXPECT_NEAR(key.of_shifts(d.data(), s_after), expected, 1e-12 * (1.0 + std::abs(expected)));
      EXPECT_NEAR(key.of_estimate(after, s_after), expected, 1e-12 * (1.0 + std::abs(expected)));
      // A uniform change of scale alone: the spectrum of a shape scaled about itself.
      key.update(true, 1.0);
      const Eigen::VectorXd shrunk_spectrum = in / 0.95;  // area x 0.95, eigenvalues / 0.95
      Eigen::VectorXd zero = Eigen::VectorXd::Zero(k);
      detail::MarginalCost at_input(cost, in, in, 0, 0.0);
      at_input.update(true, 1.0);
      const Eigen::VectorXd shift = shrunk_spectrum - in;
      EXPECT_NEAR(at_input.of_shifts(shift.data(), 0.95), 0.0, 1e-12);  // charged nothing
      EXPECT_GT(at_input.of_shifts(shift.data(), 1.0), 1e-6);           // charged as it is
      EXPECT_NEAR(at_input.of_shifts(zero.data(), 1.0), 0.0, 1e-15);
    }
  }
}

/// Two spheres; the smaller one shrunk: keep_area_shares() scales it back to the ratio of
/// the larger, which does not move; a component that lost almost all of its area is
/// scaled by at most kMaxAreaScale.
TEST(ComponentAreas, KeepTheirShares) {
  const Mesh big = test::icosphere(2, 1.0), small = test::icosphere(2, 0.3);
  const Mesh input = side_by_side(big, small, {3.0, 0.0, 0.0});
  Index n = 0;
  const std::vector<Index> labels = component_labels(input, &n);
  ASSERT_EQ(n, 2);
  const std::vector<double> area_in = component_areas(input, labels, 2);
  for (const double shrink : {0.8, 0.1}) {
    EditMesh mesh(input);
    for (Index v = big.num_vertices(); v < input.num_vertices(); ++v)  // about its centre
      mesh.set_position(v, Eigen::Vector3d(3.0, 0.0, 0.0) +
                               shrink * (mesh.position(v) - Eigen::Vector3d(3.0, 0.0, 0.0)));
    const Eigen::Vector3d big0 = mesh.position(0);
    EXPECT_EQ(detail::keep_area_shares(mesh, labels, area_in), 1);
    EXPECT_EQ(mesh.position(0), big0);
    const std::vector<double> area = component_areas(mesh.to_mesh(), labels, 2);
    EXPECT_NEAR(area[0] / area_in[0], 1.0, 1e-12);
    const double expected =
        std::min(1.0, shrink * shrink * detail::kMaxAreaScale * detail::kMaxAreaScale);
    EXPECT_NEAR(area[1] / area_in[1], expected, 1e-9) << "shrink " << shrink;
  }
  EditMesh one(big);  // one component: nothing to do
  EXPECT_EQ(detail::keep_area_shares(one, std::vector<Index>(big.num_vertices(), 0), {4.0}), 0);
}

/// Small parts beside a main mesh, each left with about a dozen vertices: trying the
/// plane quadrics' minimum off the edge (FastOptions::part_optimum, the default) keeps
/// their vertices nearer their own input surface than merged vertices on the edges do,
/// and the output is as valid and keeps every part.
TEST(ComponentAreas, SmallPartsKeepTheirSurfaceOffTheEdge) {
  Mesh input = test::icosphere(3, 1.0);
  const Index body = input.num_vertices();
  const Mesh part = test::icosphere(2, 0.2);
  for (int axis = 0; axis < 3; ++axis)
    for (const double side : {2.5, -2.5}) {
      Eigen::RowVector3d at = Eigen::RowVector3d::Zero();
      at[axis] = side;
      input = side_by_side(input, part, at);
    }
  const InputSurface surface(input);
  auto part_distance = [&](const SimplifyResult& r) {  // mean over the parts' vertices
    Index n_body = 0;
    double sum = 0.0;
    Index n = 0;
    for (Index v = 0; v < r.mesh.num_vertices(); ++v) {
      const Eigen::Vector3d q = r.mesh.V.row(v).transpose();
      if (q.norm() < 1.5) {
        ++n_body;
        continue;
      }
      const SurfacePoint s = surface.closest(q);
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int i = 0; i < s.count; ++i) p += s.weight[i] * input.V.row(s.vertex[i]).transpose();
      sum += (q - p).norm();
      ++n;
    }
    EXPECT_GT(n_body, 0);
    return n > 0 ? sum / n : 0.0;
  };
  SimplifyOptions o;
  o.target_vertices = 400;
  const SimplifyResult with = simplify(input, o);
  o.fast.part_optimum = false;
  const SimplifyResult without = simplify(input, o);
  for (const SimplifyResult* r : {&with, &without}) {
    ASSERT_TRUE(r->reached_target);
    const MeshStats st = mesh_stats(r->mesh);
    EXPECT_TRUE(st.manifold && st.oriented);
    EXPECT_EQ(st.components, 7);
  }
  EXPECT_GT(input.num_vertices() - body, 6 * 100);
  const double d_with = part_distance(with), d_without = part_distance(without);
  EXPECT_LT(d_with, 0.95 * d_without) << d_with << " against " << d_without;  // 0.032, 0.036
}

/// The unit-area spectrum of a simplified mesh: with the key at the input's scale the
/// eigenvalues of the unit-area output stay closer (bunny -> 600, measured L_evd 1-15
/// 0.00015 against 0.0017 with the eigenvalues as they are, which lost 2 % of the area).
TEST(ScaleInvariant, KeepsTheUnitAreaSpectrum) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  SimplifyOptions o;
  o.target_vertices = 600;
  const SimplifyResult scaled = simplify(bunny, o);
  o.fast.scale_invariant = false;
  const SimplifyResult raw = simplify(bunny, o);
  ASSERT_TRUE(scaled.reached_target && raw.reached_target);
  EvaluationOptions eo;
  eo.k_eval = 30;
  const SpectralEvaluation a = evaluate_spectral(bunny, scaled.mesh, scaled.P, eo);
  const SpectralEvaluation b = evaluate_spectral(bunny, raw.mesh, raw.P, eo);
  EXPECT_LT(a.levd, 0.5 * b.levd);
  EXPECT_LT(a.eig_rel_err_first, b.eig_rel_err_first);
}

/// A mesh of two components of different sizes: simplified, both keep the same share of
/// the area, and the global (final) stage gives each the eigenvalues of its share.
TEST(ComponentAreas, SimplifiedComponentsKeepTheirShares) {
  const Mesh input =
      side_by_side(test::icosphere(4, 1.0), test::icosphere(3, 0.6), {3.0, 0.0, 0.0});
  Index n = 0;
  const std::vector<Index> labels = component_labels(input, &n);
  ASSERT_EQ(n, 2);
  const std::vector<double> area_in = component_areas(input, labels, 2);
  SimplifyOptions o;
  o.target_vertices = 500;
  o.k = 20;
  const SimplifyResult r = simplify(input, o);
  ASSERT_TRUE(r.reached_target) << r.message;
  // Output vertices keep their input indices' order: map them back by position.
  std::vector<Index> out_labels;
  const std::vector<Index> out_components = component_labels(r.mesh, &n);
  ASSERT_EQ(n, 2);
  // The first output vertex belongs to the larger sphere (it comes first in the input).
  const Index first = out_components[0];
  std::vector<Index> relabel(2);
  relabel[static_cast<size_t>(first)] = 0;
  relabel[static_cast<size_t>(1 - first)] = 1;
  for (Index v = 0; v < r.mesh.num_vertices(); ++v)
    out_labels.push_back(relabel[static_cast<size_t>(out_components[v])]);
  const std::vector<double> area = component_areas(r.mesh, out_labels, 2);
  EXPECT_NEAR((area[1] / area_in[1]) / (area[0] / area_in[0]), 1.0, 1e-9);
  // The final stage: each component tracks 1.5 x its share of global_k, at least 4.
  ASSERT_FALSE(r.levels.empty());
  const LevelReport& last = r.levels.back();
  ASSERT_TRUE(last.global);
  ASSERT_EQ(last.partition_k.size(), 2u);
  const double total = area_in[0] + area_in[1];
  std::vector<int> expected;
  for (double a : area_in)
    expected.push_back(std::clamp(static_cast<int>(std::ceil(1.5 * r.global_k * a / total)),
                                  std::min(4, r.global_k), r.global_k));
  std::vector<int> got = last.partition_k;
  std::sort(got.begin(), got.end());
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(got, expected);
  EXPECT_NE(got.front(), got.back());  // the shares differ
  EditMesh check(r.mesh);
  std::string why;
  EXPECT_TRUE(check.validate(&why)) << why;
}

/// Component c of m (labels per vertex) as a mesh of its own.
Mesh component_mesh(const Mesh& m, const std::vector<Index>& labels, Index c) {
  std::vector<int> index(static_cast<size_t>(m.num_vertices()), -1);
  Mesh out;
  std::vector<Eigen::RowVector3d> V;
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (labels[v] == c) {
      index[static_cast<size_t>(v)] = static_cast<int>(V.size());
      V.push_back(m.V.row(v));
    }
  std::vector<Eigen::RowVector3i> F;
  for (Index f = 0; f < m.num_faces(); ++f)
    if (labels[m.F(f, 0)] == c)
      F.emplace_back(index[m.F(f, 0)], index[m.F(f, 1)], index[m.F(f, 2)]);
  out.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (size_t i = 0; i < V.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = V[i];
  out.F.resize(static_cast<Eigen::Index>(F.size()), 3);
  for (size_t i = 0; i < F.size(); ++i) out.F.row(static_cast<Eigen::Index>(i)) = F[i];
  return out;
}

/// The first nonzero eigenvalue of a connected mesh times its area (scale-free).
double first_eigenvalue_times_area(const Mesh& m) {
  const Eigen::VectorXd mass = barycentric_mass(m);
  const EigenPairs e = generalized_eigs(cotan_laplacian(m), mass, 2);
  return e.values[1] * mass.sum();
}

/// A mesh of a large component and small ones: each small component's piece tracks its
/// share of the mesh's eigenvalues from the first level on, not k of its own (L_evd
/// weighs an eigenvalue's relative error by about its square root, so over k = 30 of a
/// small ellipsoid's own the first ones were given up for the rest: one lost 47 % of
/// its first eigenvalue in a 44-component case; here one of 40 vertices lost 44 %).
/// Every small ellipsoid of 30 vertices or more keeps its first eigenvalue within 10 %.
TEST(ComponentAreas, SmallComponentsKeepTheirFirstEigenvalue) {
  Mesh input = read_mesh(test::data_path("bunny.off"));
  normalize_unit_area(input);
  const Mesh ball = test::icosphere(3, 1.0);
  const Eigen::RowVector3d lo = input.V.colwise().minCoeff(), hi = input.V.colwise().maxCoeff();
  const int parts = 8;
  for (int i = 0; i < parts; ++i) {
    Mesh e = ball;
    const double size = 0.06 + 0.01 * i;  // area shares of about 1-3 %
    const Eigen::RowVector3d axes(size, 0.7 * size, 0.5 * size);
    e.V = e.V.array().rowwise() * axes.array();
    const Eigen::RowVector3d at(lo.x() + (hi.x() - lo.x()) * i / (parts - 1.0), lo.y(),
                                hi.z() + 0.5);
    input = side_by_side(input, e, at);
  }
  Index n = 0;
  const std::vector<Index> labels = component_labels(input, &n);
  ASSERT_EQ(n, parts + 1);
  SimplifyOptions o;
  o.target_vertices = 900;
  o.vertices_per_partition = 3000;  // partitioned, as a large scan would be
  const SimplifyResult r = simplify(input, o);
  ASSERT_TRUE(r.reached_target) << r.message;
  ASSERT_FALSE(r.levels.empty());
  // From the first level on, the small components track fewer than k eigenvalues.
  const std::vector<int>& first = r.levels.front().partition_k;
  ASSERT_GE(first.size(), static_cast<size_t>(parts + 1));
  EXPECT_EQ(*std::max_element(first.begin(), first.end()), r.k);
  EXPECT_LT(*std::min_element(first.begin(), first.end()), r.k);
  Index m = 0;
  const std::vector<Index> out_labels = component_labels(r.mesh, &m);
  ASSERT_EQ(m, n);
  // Input and output components by their first vertex (the output keeps the order).
  for (Index c = 1; c < n; ++c) {  // component 0 is the bunny
    const Mesh a = component_mesh(input, labels, c);
    const Mesh b = component_mesh(r.mesh, out_labels, c);
    ASSERT_GE(b.num_vertices(), 4);
    const double before = first_eigenvalue_times_area(a), after = first_eigenvalue_times_area(b);
    // Below about 30 vertices an ellipsoid's coarse discretisation itself lowers it.
    const double tolerance = b.num_vertices() >= 30 ? 0.1 : 0.4;
    EXPECT_NEAR(after / before, 1.0, tolerance)
        << "component " << c << ": " << b.num_vertices() << " vertices";
  }
}

}  // namespace
}  // namespace specsimp
