// SPDX-License-Identifier: GPL-3.0-or-later
// The fast engine's estimators (src/simplify/fast/estimator.h) against exact
// eigensolves (issue 14 item 2): on an icosphere (repeated eigenvalues: clusters) and on
// a partition of the bunny (a patch with a border), for trial collapses (u <- v, 1/2):
//  - the projected matrices of the restricted basis Q Phi that the star's terms add up
//    are (Q Phi)^T L' (Q Phi) and (Q Phi)^T M' (Q Phi) of the collapsed partition;
//  - the first-order estimates track the exact eigenvalues of the collapsed partition
//    (far closer than the eigenvalues before the collapse), and the Schur correction
//    over the merged vertex's ring is closer still;
//  - the commit's k x k Rayleigh-Ritz problem matches the enriched (k + |S|)-dimensional
//    problem on [Q Phi, hat functions of S] from above (it is a subspace of it);
//  - the basis's rows computed on demand by two threads at once are those of one thread,
//    bit for bit.
#include <specsimp/edit_mesh.h>
#include <specsimp/eigen.h>
#include <specsimp/io.h>
#include <specsimp/operators.h>
#include <specsimp/partition.h>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "../src/simplify/fast/estimator.h"
#include "../src/simplify/fast/ritz_basis.h"
#include "../src/simplify/fast/star.h"
#include "../src/simplify/piece_work.h"
#include "test_meshes.h"

using namespace specsimp;
using namespace specsimp::detail;

namespace {

Eigen::VectorXd sorted(Eigen::VectorXd x) {
  std::sort(x.data(), x.data() + x.size());
  return x;
}

/// One partition (the vertices labelled 0) of a mesh with its exact Ritz basis.
class Partition {
 public:
  Partition(const Mesh& input, std::vector<int> labels, int k)
      : mesh_(input), labels_(std::move(labels)) {
    work_.id = 0;
    for (Index v = 0; v < mesh_.vertex_capacity(); ++v)
      if (labels_[v] == 0) work_.vertices.push_back(v);
    for (Index f = 0; f < mesh_.face_capacity(); ++f) {
      const auto& t = mesh_.face(f);
      if (labels_[t[0]] == 0 && labels_[t[1]] == 0 && labels_[t[2]] == 0) work_.faces.push_back(f);
    }
    std::vector<int> local;
    const Mesh sub = piece_submesh(mesh_, work_, local);
    const EigenPairs e = generalized_eigs(cotan_laplacian(sub), barycentric_mass(sub), k);
    basis_.reset(e.values, e.vectors, local);
  }

  const EditMesh& mesh() const { return mesh_; }
  const RitzBasis& basis() const { return basis_; }
  StarEstimator estimator() const { return StarEstimator(mesh_, view(), basis_); }
  PieceView view() const { return PieceView{mesh_, labels_, work_}; }

  /// Edges (u < v) with both ends inside whose midpoint collapse is legal, every
  /// `stride`-th of them.
  std::vector<std::pair<Index, Index>> edges(size_t stride) const {
    std::vector<std::pair<Index, Index>> all;
    for (Index u : work_.vertices)
      for (Index v : mesh_.neighbors(u))
        if (v > u && labels_[v] == 0 &&
            mesh_.check_collapse(u, v, 0.5, LegalityOptions{}) == CollapseCheck::Legal)
          all.emplace_back(u, v);
    std::vector<std::pair<Index, Index>> picked;
    for (size_t i = 0; i < all.size(); i += stride) picked.push_back(all[i]);
    return picked;
  }

  /// The partition's operator after collapsing (u <- v, 1/2), and the restricted basis
  /// Q Phi and the hat functions of `hats` (kernel ids) as columns on its vertices.
  struct Collapsed {
    Eigen::MatrixXd L, M;  // dense: small partitions
    Eigen::VectorXd lambda;
    Eigen::MatrixXd X, E;
  };
  Collapsed collapse(Index u, Index v, int k, const std::vector<Index>& hats = {}) const {
    EditMesh after = mesh_;
    after.collapse(u, v, 0.5);
    std::vector<int> local;
    const Mesh sub = piece_submesh(after, work_, local);
    Collapsed c;
    c.L = Eigen::MatrixXd(cotan_laplacian(sub));
    c.M = barycentric_mass(sub).asDiagonal();
    c.lambda = generalized_eigs(cotan_laplacian(sub), barycentric_mass(sub), k).values;
    const PieceView v0 = view();
    c.X = Eigen::MatrixXd::Zero(sub.num_vertices(), basis_.k());
    for (size_t s = 0; s < work_.vertices.size(); ++s) {
      if (local[s] < 0) continue;
      const Index w = work_.vertices[s];
      c.X.row(local[s]) = w == u
                              ? (0.5 * (basis_.ritz(v0.slot(u)) + basis_.ritz(v0.slot(v)))).eval()
                              : basis_.ritz(static_cast<int>(s)).eval();
    }
    c.E = Eigen::MatrixXd::Zero(sub.num_vertices(), static_cast<Eigen::Index>(hats.size()));
    for (size_t i = 0; i < hats.size(); ++i) {
      const int l = local[v0.slot(hats[i])];
      if (l >= 0) c.E(l, static_cast<Eigen::Index>(i)) = 1.0;
    }
    return c;
  }

 private:
  EditMesh mesh_;
  std::vector<int> labels_;
  PieceWork work_;
  RitzBasis basis_;
};

/// Mean relative errors of the estimates over the nonzero eigenvalues of many edges.
struct Errors {
  double before = 0, first = 0, screen = 0, corrected = 0;
  int count = 0;
};

Errors estimate_errors(const Partition& p, const std::vector<std::pair<Index, Index>>& edges) {
  const StarEstimator est = p.estimator();
  const Eigen::Index k = p.basis().k();
  Scratch sc;
  Errors e;
  for (const auto& [u, v] : edges) {
    est.prepare_star(u, v, sc, true);
    FirstOrder fo;
    est.first_order(u, v, 0.5, sc, fo);
    const Eigen::VectorXd first = sorted(fo.est), screen = sorted(fo.screen);
    est.correct(u, v, 0.5, fo, sc);
    const Eigen::VectorXd corrected = sorted(fo.est);
    const Eigen::VectorXd exact = p.collapse(u, v, static_cast<int>(k)).lambda;
    for (Eigen::Index i = 0; i < k; ++i) {
      if (exact[i] < 1e-8 * exact[k - 1]) continue;  // a zero eigenvalue
      e.before += std::abs(p.basis().lambda()[i] - exact[i]) / exact[i];
      e.first += std::abs(first[i] - exact[i]) / exact[i];
      e.screen += std::abs(screen[i] - exact[i]) / exact[i];
      e.corrected += std::abs(corrected[i] - exact[i]) / exact[i];
      ++e.count;
    }
  }
  e.before /= e.count;
  e.first /= e.count;
  e.screen /= e.count;
  e.corrected /= e.count;
  return e;
}

std::vector<int> all_inside(const Mesh& m) { return std::vector<int>(m.num_vertices(), 0); }

/// The bunny in 8 METIS parts; the test partition is part 0 (about 440 vertices, with a
/// border where the operator is the partition's own, as in the engine).
Partition bunny_patch(int k) {
  const Mesh bunny = read_mesh(test::data_path("bunny.off"));
  std::vector<Index> ids;  // every vertex is alive: graph vertex i is vertex i
  return Partition(bunny, partition_graph(compact_graph(EditMesh(bunny), ids), 8), k);
}

/// first_ratio: the first-order estimates' error at most this fraction of the error of
/// keeping the eigenvalues as they were; corrected_ratio: the corrected ones' at most
/// this fraction of the first-order error.
void expect_estimates_track_exact(const Partition& p,
                                  const std::vector<std::pair<Index, Index>>& edges,
                                  double first_ratio, double corrected_ratio) {
  ASSERT_GE(edges.size(), 20u);
  const Errors e = estimate_errors(p, edges);
  SCOPED_TRACE(testing::Message() << "mean relative errors over " << e.count
                                  << " eigenvalues: before " << e.before << ", first order "
                                  << e.first << ", screening " << e.screen << ", corrected "
                                  << e.corrected);
  EXPECT_LT(e.first, first_ratio * e.before);
  EXPECT_LT(e.screen, e.first);
  EXPECT_LT(e.corrected, corrected_ratio * e.first);
}

}  // namespace

TEST(FastEstimators, ProjectedMatricesAreThoseOfTheCollapsedPartition) {
  const Mesh sphere = test::icosphere(2);
  const Partition p(sphere, all_inside(sphere), 8);
  const Partition q = bunny_patch(8);
  for (const Partition* part : {&p, &q}) {
    const StarEstimator est = part->estimator();
    for (const auto& [u, v] : part->edges(37)) {
      Scratch sc;
      Eigen::MatrixXd A, B, W;
      est.commit_system(u, v, 0.5, /*local_correction=*/false, sc, A, B, W);
      EXPECT_EQ(W.size(), 0);
      const auto c = part->collapse(u, v, 8);
      const Eigen::MatrixXd exact_A = c.X.transpose() * c.L * c.X;
      const Eigen::MatrixXd exact_B = c.X.transpose() * c.M * c.X;
      EXPECT_LT((A - exact_A).norm(), 1e-9 * exact_A.norm()) << u << " " << v;
      EXPECT_LT((B - exact_B).norm(), 1e-9 * exact_B.norm()) << u << " " << v;
    }
  }
}

TEST(FastEstimators, IcosphereEstimatesTrackExactEigenvalues) {
  const Mesh sphere = test::icosphere(2);  // eigenvalues in clusters of 3, 5, 7
  const Partition p(sphere, all_inside(sphere), 16);
  EXPECT_FALSE(p.basis().clusters().empty());
  // Measured (2026-12-16): before 1.08e-3, first order 5.8e-4, screening 3.3e-4,
  // corrected 3.1e-4. A cluster's eigenvalues split by the collapse are the hard case.
  expect_estimates_track_exact(p, p.edges(11), 0.7, 0.7);
}

TEST(FastEstimators, BunnyPatchEstimatesTrackExactEigenvalues) {
  const Partition p = bunny_patch(12);
  // Measured (2026-12-16): before 6.4e-4, first order 1.7e-4, screening 9.6e-5,
  // corrected 2.9e-5.
  expect_estimates_track_exact(p, p.edges(29), 0.5, 0.25);
}

TEST(FastEstimators, CommitProblemMatchesTheEnrichedProblemFromAbove) {
  const Mesh sphere = test::icosphere(2);
  const Partition p(sphere, all_inside(sphere), 8);
  const Partition q = bunny_patch(8);
  for (const Partition* part : {&p, &q}) {
    const StarEstimator est = part->estimator();
    int compared = 0;
    for (const auto& [u, v] : part->edges(41)) {
      Scratch sc;
      Eigen::MatrixXd Af, Bf, W;
      est.commit_system(u, v, 0.5, /*local_correction=*/true, sc, Af, Bf, W);
      ASSERT_GT(W.rows(), 0) << "no enrichment at " << u << " " << v;
      const std::vector<Index> S = sc.local.S;
      const Eigen::VectorXd reduced =
          Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(Af, Bf).eigenvalues();
      const auto c = part->collapse(u, v, 8, S);
      Eigen::MatrixXd basis(c.X.rows(), c.X.cols() + c.E.cols());
      basis << c.X, c.E;
      const Eigen::MatrixXd K = basis.transpose() * c.L * basis;
      const Eigen::MatrixXd G = basis.transpose() * c.M * basis;
      const Eigen::VectorXd enriched =
          Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd>(K, G).eigenvalues().head(
              reduced.size());
      const double scale = enriched.cwiseAbs().maxCoeff();
      for (Eigen::Index i = 0; i < reduced.size(); ++i) {
        // A subspace of the enriched space: its Ritz values are upper bounds...
        EXPECT_GE(reduced[i], enriched[i] - 1e-9 * scale) << i;
        // ...and close ones (the first-order directions of the enrichment).
        EXPECT_LE(reduced[i] - enriched[i], 1e-4 * std::max(enriched[i], 1e-3 * scale)) << i;
      }
      ++compared;
    }
    EXPECT_GE(compared, 10);
  }
}

// solve_rayleigh_ritz() near (diag(lambda), I): first-order theory between weakly
// coupled basis vectors, the exact solve inside each strongly coupled group (here the
// pairs 2-3 and 6-7-8, close eigenvalues mixed by the perturbation). Its eigenpairs
// must be those of the dense solve to second order in the perturbation.
TEST(FastEstimators, RayleighRitzMatchesTheDenseSolveToSecondOrder) {
  const int k = 12;
  Eigen::VectorXd lambda(k);
  lambda << 0, 1.0, 2.0, 2.001, 3.5, 4.0, 5.0, 5.002, 5.004, 6.5, 7.0, 8.0;
  // The basis needs rows; their values do not matter here.
  const Eigen::MatrixXd vectors = Eigen::MatrixXd::Identity(k, k);
  std::vector<int> local(k);
  for (int i = 0; i < k; ++i) local[i] = i;
  RitzBasis basis;
  basis.reset(lambda, vectors, local);
  for (const double eps : {1e-5, 1e-6}) {
    // A fixed symmetric perturbation of unit size, plus couplings inside the groups.
    Eigen::MatrixXd E(k, k), F(k, k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j <= i; ++j) {
        E(i, j) = E(j, i) = std::sin(1.0 + 3 * i + 7 * j);
        F(i, j) = F(j, i) = 0.5 * std::cos(2.0 + 5 * i + 3 * j);
      }
    Eigen::MatrixXd A = Eigen::MatrixXd(lambda.asDiagonal()) + eps * E;
    Eigen::MatrixXd B = Eigen::MatrixXd::Identity(k, k) + eps * F;
    for (const auto& [i, j] : {std::pair{2, 3}, std::pair{6, 7}, std::pair{7, 8}}) {
      A(i, j) += 1e-3;  // rotations ~ 0.5 and more: far from first order
      A(j, i) += 1e-3;
    }
    Eigen::VectorXd values;
    Eigen::MatrixXd Y;
    ASSERT_TRUE(basis.solve_rayleigh_ritz(A, B, values, Y));
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> dense(A, B);
    for (int j = 0; j < k; ++j) {
      EXPECT_NEAR(values[j], dense.eigenvalues()[j], 200 * eps * eps) << "eps " << eps << " j " << j;
      // A Ritz pair: residual and B-orthonormality to second order.
      const Eigen::VectorXd r = A * Y.col(j) - values[j] * B * Y.col(j);
      EXPECT_LT(r.norm(), 200 * eps * eps) << "eps " << eps << " j " << j;
    }
    const Eigen::MatrixXd G = Y.transpose() * B * Y - Eigen::MatrixXd::Identity(k, k);
    EXPECT_LT(G.cwiseAbs().maxCoeff(), 200 * eps * eps) << "eps " << eps;
  }
}

// Two threads ask for every row of a rotated basis at once, in the same order (so
// that one is often at a row the other is computing), over several rotations: each gets
// the rows one thread computes alone, bit for bit, and they stay cached.
TEST(FastEstimators, RowsComputedByTwoThreadsAtOnceAreThoseOfOne) {
  const int n = 2000, k = 30;
  Eigen::VectorXd lambda(k);
  Eigen::MatrixXd vectors(n, k);
  for (int j = 0; j < k; ++j) {
    lambda[j] = j;
    for (int i = 0; i < n; ++i) vectors(i, j) = std::sin(0.37 * i + 1.3 * j + 0.01 * i * j);
  }
  std::vector<int> local(n);
  for (int i = 0; i < n; ++i) local[i] = i;
  RitzBasis alone, shared;
  alone.reset(lambda, vectors, local);
  shared.reset(lambda, vectors, local);
  for (int round = 0; round < 8; ++round) {
    // A rotation (a Givens rotation per adjacent pair), so that a row is a product
    // phi Y and not a copy; every row is stale after it.
    Eigen::MatrixXd Yc = Eigen::MatrixXd::Identity(k, k);
    for (int j = round % 2; j + 1 < k; j += 2) {
      const double c = std::cos(0.1 * (j + 1 + round)), s = std::sin(0.1 * (j + 1 + round));
      Yc(j, j) = c;
      Yc(j + 1, j + 1) = c;
      Yc(j, j + 1) = -s;
      Yc(j + 1, j) = s;
    }
    alone.rotate(lambda, Yc, Eigen::MatrixXd(0, k), {});
    shared.rotate(lambda, Yc, Eigen::MatrixXd(0, k), {});
    Eigen::MatrixXd expected(n, k);
    for (int s = 0; s < n; ++s) expected.row(s) = alone.ritz(s);

    shared.set_concurrent(true);
    Eigen::MatrixXd got[2] = {Eigen::MatrixXd(n, k), Eigen::MatrixXd(n, k)};
    std::atomic<int> ready{0};
    const auto ask = [&](int t) {
      ready.fetch_add(1);
      while (ready.load() < 2) {
      }
      for (int s = 0; s < n; ++s) got[t].row(s) = shared.ritz(s);
    };
    std::thread other(ask, 1);
    ask(0);
    other.join();
    shared.set_concurrent(false);
    for (int t = 0; t < 2; ++t)
      for (int s = 0; s < n; ++s)
        for (int j = 0; j < k; ++j)
          ASSERT_EQ(got[t](s, j), expected(s, j))
              << "round " << round << " thread " << t << " row " << s;
    for (int s = 0; s < n; ++s)
      for (int j = 0; j < k; ++j)
        ASSERT_EQ(shared.ritz(s)[j], expected(s, j)) << "round " << round << " row " << s;
  }
}
