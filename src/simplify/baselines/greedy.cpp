// SPDX-License-Identifier: GPL-3.0-or-later
// Greedy midpoint edge collapse with a lazily updated priority queue, and the two
// baselines built on it: shortest edge first ("uniform") and the eigenvector residual
// cost of Lescoat et al. 2020 ("lowpass").
#include "baselines.h"

#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/operators.h>
#include <specsimp/edit_mesh.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <queue>
#include <vector>

namespace specsimp::detail {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kMidpoint = 0.5;

/// Greedy collapse loop shared by the baselines. A heap entry carries the stamps of
/// both endpoints when it was scored; any change around a vertex bumps its stamp, so
/// stale entries are recognised on pop and skipped. After a collapse at u every edge
/// at u's closed one-ring is re-scored. When the heap runs dry before the target, all
/// edges are re-scored once more (legality may have changed farther away); the loop
/// stops when a full sweep finds no legal collapse. Collapses are at the midpoint, but
/// an edge with a locked end keeps that end in place (EditMesh::orient_for_locks()).
class GreedyCollapser {
 public:
  struct Entry {
    double cost;
    Index u, v;
    double alpha;
    std::uint32_t su, sv;
    bool operator<(const Entry& o) const {  // min-heap on (cost, u, v): deterministic
      if (cost != o.cost) return cost > o.cost;
      if (u != o.u) return u > o.u;
      return v > o.v;
    }
  };

  /// check_on_push: test legality before scoring (needed when the cost performs a
  /// trial collapse), without the input-surface rule (its closest-point queries are
  /// the costly part); all rules are tested again on pop.
  GreedyCollapser(EditMesh& mesh, ProjectionTracker& tracker, const LegalityOptions& legality,
                  bool check_on_push)
      : mesh_(mesh), tracker_(tracker), legality_(legality), push_legality_(legality),
        check_on_push_(check_on_push), stamp_(static_cast<size_t>(mesh.vertex_capacity()), 0) {
    push_legality_.check_input_surface = false;
  }

  /// cost(u, v, alpha): score of collapsing v into u at alpha (u survives).
  /// committed(record): called after each collapse, before re-scoring.
  /// Returns the number of collapses done.
  template <class Cost, class Committed>
  Index run(Index collapses_wanted, Cost&& cost, Committed&& committed) {
    Index done = 0;
    bool progress_since_sweep = true;
    while (done < collapses_wanted) {
      if (heap_.empty()) {
        if (!progress_since_sweep) break;
        progress_since_sweep = false;
        sweep(cost);
        continue;
      }
      const Entry e = heap_.top();
      heap_.pop();
      if (!mesh_.vertex_alive(e.u) || !mesh_.vertex_alive(e.v) || stamp_[e.u] != e.su ||
          stamp_[e.v] != e.sv)
        continue;
      if (mesh_.check_collapse(e.u, e.v, e.alpha, legality_) != CollapseCheck::Legal) continue;
      const CollapseRecord record = mesh_.collapse(e.u, e.v, e.alpha);
      tracker_.apply(record);
      committed(record);
      ++done;
      progress_since_sweep = true;
      ring_ = mesh_.neighbors(e.u);
      ring_.push_back(e.u);
      ++stamp_[e.v];
      for (Index w : ring_) ++stamp_[w];
      for (Index w : ring_)
        for (Index x : mesh_.neighbors(w)) {
          // Each edge once: skip (w, x) when x is in the ring too and comes first.
          if (x < w && std::find(ring_.begin(), ring_.end(), x) != ring_.end()) continue;
          push(w, x, cost);
        }
    }
    return done;
  }

 private:
  template <class Cost>
  void sweep(Cost& cost) {
    heap_ = {};
    for (Index f = 0; f < mesh_.face_capacity(); ++f) {
      if (!mesh_.face_alive(f)) continue;
      const auto& t = mesh_.face(f);
      for (int c = 0; c < 3; ++c) {
        const Index a = t[c], b = t[(c + 1) % 3];
        // Each interior edge appears in two faces, once in each direction: take a < b,
        // plus boundary edges (one face) whichever way they run.
        if (a < b || mesh_.is_boundary_edge(a, b)) push(a, b, cost);
      }
    }
  }

  template <class Cost>
  void push(Index a, Index b, Cost& cost) {
    Index u = std::min(a, b), v = std::max(a, b);
    double alpha = kMidpoint;
    if (!mesh_.orient_for_locks(u, v, alpha)) return;
    if (check_on_push_ && mesh_.check_collapse(u, v, alpha, push_legality_) != CollapseCheck::Legal)
      return;
    heap_.push({cost(u, v, alpha), u, v, alpha, stamp_[u], stamp_[v]});
  }

  EditMesh& mesh_;
  ProjectionTracker& tracker_;
  LegalityOptions legality_;
  LegalityOptions push_legality_;
  bool check_on_push_;
  std::vector<std::uint32_t> stamp_;
  std::priority_queue<Entry> heap_;
  std::vector<Index> ring_;
};

void finish(const EditMesh& mesh, const ProjectionTracker& tracker, SimplifyResult& result) {
  std::vector<Index> old_to_new;
  result.mesh = mesh.to_mesh(&old_to_new);
  result.P = tracker.matrix(old_to_new);
}

/// Lescoat et al.'s residual, restricted: per vertex the rows of P F and P Z.
class LowpassCost {
 public:
  LowpassCost(EditMesh& mesh, Eigen::MatrixXd F, Eigen::MatrixXd Z)
      : mesh_(mesh), F_(std::move(F)), Z_(std::move(Z)),
        fu_(F_.cols()), zu_(F_.cols()), lf_(F_.cols()) {}

  /// Residual after collapsing v into u at alpha, over u and its new ring. Scored on a
  /// trial collapse that is undone before returning.
  double operator()(Index u, Index v, double alpha) {
    merged_ = u;
    fu_ = ((1.0 - alpha) * F_.row(u) + alpha * F_.row(v)).transpose();
    zu_ = ((1.0 - alpha) * Z_.row(u) + alpha * Z_.row(v)).transpose();
    const CollapseRecord trial = mesh_.collapse(u, v, alpha);
    double cost = residual(u);
    for (Index w : mesh_.neighbors(u)) cost += residual(w);
    mesh_.undo(trial);
    merged_ = -1;
    return cost;
  }

  /// Restricts F and Z through a committed collapse (rows of Q, Eq. 4.3).
  void apply(const CollapseRecord& r) {
    F_.row(r.u) = (1.0 - r.alpha) * F_.row(r.u) + r.alpha * F_.row(r.v);
    Z_.row(r.u) = (1.0 - r.alpha) * Z_.row(r.u) + r.alpha * Z_.row(r.v);
  }

 private:
  // Row x of P F (or of P Z), with the merged row of a trial collapse.
  Eigen::Ref<const Eigen::VectorXd> frow(Index x) const {
    if (x == merged_) return fu_;
    return F_.row(x).transpose();
  }
  Eigen::Ref<const Eigen::VectorXd> zrow(Index x) const {
    if (x == merged_) return zu_;
    return Z_.row(x).transpose();
  }

  /// m~_w |(P Z)_w - (M~^-1 L~ P F)_w|^2 with the cotan row of w and its barycentric mass.
  double residual(Index w) {
    lf_.setZero();
    double mass = 0.0;
    const auto fw = frow(w);
    for (Index f : mesh_.star(w)) {
      if (!mesh_.face_alive(f)) continue;
      const auto& t = mesh_.face(f);
      const int c = t[0] == w ? 0 : (t[1] == w ? 1 : 2);
      const Index a = t[(c + 1) % 3], b = t[(c + 2) % 3];
      const Eigen::Vector3d& pw = mesh_.position(w);
      const Eigen::Vector3d& pa = mesh_.position(a);
      const Eigen::Vector3d& pb = mesh_.position(b);
      mass += 0.5 * (pa - pw).cross(pb - pw).norm() / 3.0;
      // The angle at b is opposite edge (w, a); the angle at a is opposite (w, b).
      // Degenerate faces add nothing, as in cotan_laplacian().
      Eigen::Vector3d cot;
      if (!face_cotangents(pw, pa, pb, &cot)) continue;
      lf_ += 0.5 * cot[2] * (fw - frow(a));
      lf_ += 0.5 * cot[1] * (fw - frow(b));
    }
    if (!(mass > 0.0)) return 0.0;
    return mass * (zrow(w) - lf_ / mass).squaredNorm();
  }

  EditMesh& mesh_;  ///< trial collapses are made and undone on it
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> F_, Z_;
  Eigen::VectorXd fu_, zu_, lf_;
  Index merged_ = -1;
};

}  // namespace

void simplify_uniform(const Mesh& input, Index target, const SimplifyOptions& options,
                      ProgressReporter& reporter, SimplifyResult& result) {
  const auto t0 = Clock::now();
  EditMesh mesh(input);
  for (Index v : options.keep) mesh.set_locked(v);
  ProjectionTracker tracker(input.num_vertices());
  GreedyCollapser greedy(mesh, tracker, options.legality, /*check_on_push=*/false);
  ProgressEvery progress(reporter, input.num_vertices());
  greedy.run(
      input.num_vertices() - target,
      [&](Index u, Index v, double) { return (mesh.position(u) - mesh.position(v)).squaredNorm(); },
      [&](const CollapseRecord&) { progress.step(); });
  finish(mesh, tracker, result);
  result.seconds_simplify = std::chrono::duration<double>(Clock::now() - t0).count();
}

void simplify_lowpass(const Mesh& input, Index target, const SimplifyOptions& options,
                      ProgressReporter& reporter, SimplifyResult& result) {
  const auto t0 = Clock::now();
  const int k = options.k.value_or(0);  // simplify() resolved the default (15)
  if (k >= input.num_vertices())
    throw ParameterError("k = " + std::to_string(k) + " must be below the input's " +
                         std::to_string(input.num_vertices()) + " vertices");
  const EigenPairs eig = generalized_eigs(cotan_laplacian(input), barycentric_mass(input), k);
  result.eigensolves = 1;
  // Z = M^-1 L F = F Lambda for exact eigenvectors.
  Eigen::MatrixXd Z = eig.vectors * eig.values.asDiagonal();

  EditMesh mesh(input);
  for (Index v : options.keep) mesh.set_locked(v);
  ProjectionTracker tracker(input.num_vertices());
  LowpassCost cost(mesh, eig.vectors, std::move(Z));
  GreedyCollapser greedy(mesh, tracker, options.legality, /*check_on_push=*/true);
  ProgressEvery progress(reporter, input.num_vertices());
  greedy.run(
      input.num_vertices() - target,
      [&](Index u, Index v, double alpha) { return cost(u, v, alpha); },
      [&](const CollapseRecord& r) {
        cost.apply(r);
        progress.step();
      });
  finish(mesh, tracker, result);
  result.seconds_simplify = std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace specsimp::detail
