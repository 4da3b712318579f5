// SPDX-License-Identifier: GPL-3.0-or-later
// The thesis's engine (Algorithms 1 and 2, §3.1): in each piece every legal edge is
// scored by a trial collapse and an eigensolve of the piece, the best is collapsed,
// then `similar` more among the best `candidates` (§3.1.3), re-scored each time. The
// pieces of a pass run on TBB's workers, one task each.
#include <specsimp/eigen.h>
#include <specsimp/operators.h>
#include <specsimp/spectral_distance.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <tuple>
#include <utility>
#include <vector>

#include "../piece_engine.h"
#include "../piece_work.h"
#include "time_estimate.h"

namespace specsimp::detail {
namespace {

/// A scored collapse: v into u at alpha (the midpoint, or 0 with a locked u).
struct Candidate {
  double cost;
  Index u, v;
  double alpha;
  bool operator<(const Candidate& o) const {
    return std::tie(cost, u, v) < std::tie(o.cost, o.u, o.v);
  }
};

/// Runs Algorithms 1 (inner loop) and 2 on one piece. Touches only the piece's
/// vertices, the faces around them and their projection rows, so pieces that are not
/// neighbours run concurrently.
class ExactPiece {
 public:
  ExactPiece(EditMesh& mesh, ProjectionTracker& tracker, const std::vector<int>& labels,
             const SimplifyOptions& options)
      : mesh_(mesh), tracker_(tracker), labels_(labels), options_(options) {}

  void run(PieceWork& work) {
    work_ = &work;
    if (!work.has_reference) {
      work.lambda_in = spectrum();
      work.has_reference = true;
    }
    const int n = std::max(1, options_.exact.candidates);
    const int x = std::max(0, options_.exact.similar);
    while (work.done < work.budget && work.alive > work.floor && !work.stopped()) {
      // Full sweep: every legal edge of the partition (Algorithm 2).
      std::vector<Candidate> all = score(edges());
      if (all.empty()) {
        work.exhausted = true;
        break;
      }
      std::sort(all.begin(), all.end());
      std::vector<Candidate> best(all.begin(), all.begin() + std::min<size_t>(all.size(), n));
      commit(best[0]);
      best.erase(best.begin());
      // x similar collapses among the best n, re-scored each time (§3.1.3).
      for (int i = 0; i < x && work.done < work.budget && work.alive > work.floor; ++i) {
        std::vector<std::pair<Index, Index>> pairs;
        for (const Candidate& c : best) pairs.emplace_back(c.u, c.v);
        std::vector<Candidate> rescored = score(pairs);
        if (rescored.empty()) break;
        const Candidate pick = *std::min_element(rescored.begin(), rescored.end());
        commit(pick);
        best.erase(
            std::remove_if(best.begin(), best.end(),
                           [&](const Candidate& c) { return c.u == pick.u && c.v == pick.v; }),
            best.end());
      }
    }
  }

 private:
  bool inside(Index v) const { return labels_[v] == work_->id; }

  /// Edges with both ends in the piece, (u < v), in a deterministic order.
  std::vector<std::pair<Index, Index>> edges() const {
    std::vector<std::pair<Index, Index>> result;
    for (Index u : work_->vertices) {
      if (!mesh_.vertex_alive(u)) continue;
      for (Index w : mesh_.neighbors(u))
        if (w > u && inside(w)) result.emplace_back(u, w);
    }
    std::sort(result.begin(), result.end());
    return result;
  }

  /// Trial collapse of each legal edge, scored against Lambda_in, then undone. At the
  /// midpoint; an edge with a locked end keeps that end in place.
  std::vector<Candidate> score(const std::vector<std::pair<Index, Index>>& pairs) {
    std::vector<Candidate> out;
    out.reserve(pairs.size());
    for (auto [u, v] : pairs) {
      if (work_->stopped()) return {};
      if (!mesh_.vertex_alive(u) || !mesh_.vertex_alive(v)) continue;
      double alpha = 0.5;
      if (!mesh_.orient_for_locks(u, v, alpha)) continue;
      if (mesh_.check_collapse(u, v, alpha, options_.legality) != CollapseCheck::Legal) continue;
      const CollapseRecord rec = mesh_.collapse(u, v, alpha);
      const Eigen::VectorXd lambda_out = spectrum();
      mesh_.undo(rec);
      const double cost = spectral_cost(options_.cost, work_->lambda_in, lambda_out);
      out.push_back({cost, u, v, alpha});
    }
    return out;
  }

  void commit(const Candidate& c) {
    const CollapseRecord rec = mesh_.collapse(c.u, c.v, c.alpha);
    tracker_.apply(rec);
    work_->count_collapse();
  }

  /// First k eigenvalues of the Laplacian built on the piece's faces alone.
  Eigen::VectorXd spectrum() {
    const Mesh sub = piece_submesh(mesh_, *work_, local_);
    const int n = sub.num_vertices();
    if (n < 2) return Eigen::VectorXd::Zero(0);
    const int k = std::min(options_.k.value_or(0), n - 1);
    EigenSolverOptions eo;
    eo.compute_vectors = false;
    eo.stop = work_->stop;
    ++work_->eigensolves;
    return generalized_eigs(cotan_laplacian(sub), barycentric_mass(sub), k, eo).values;
  }

  EditMesh& mesh_;
  ProjectionTracker& tracker_;
  const std::vector<int>& labels_;
  const SimplifyOptions& options_;
  PieceWork* work_ = nullptr;
  std::vector<int> local_;
};

/// The exact engine: ExactPiece on every piece of a pass, the time estimate of the
/// progress reports.
class ExactEngine final : public PieceEngine {
 public:
  ExactEngine(const SimplifyPlan& plan, const SimplifyOptions& options)
      : plan_(plan),
        partition_levels_(static_cast<int>(plan.levels.size()) - (plan.global_stage ? 1 : 0)),
        arena_(plan.threads),
        time_estimate_(options.exact.similar) {}

  /// The estimate of this level and the planned ones after it.
  void start_level(const LevelStart& level) override {
    double later = 0;
    Index from = level.target;
    for (int next = level.level + 1; next < partition_levels_; ++next) {
      const PlannedLevel& p = plan_.levels[next];
      later += time_estimate_.units(p.partitions, from, p.target);
      from = p.target;
    }
    time_estimate_.start_level(level.parts, level.alive, level.target, later);
  }

  void run_pass(const PiecePass& pass) override {
    const std::vector<PieceWork*>& pieces = pass.pieces;
    arena_.execute([&] {
      tbb::parallel_for(
          size_t{0}, pieces.size(),
          [&](size_t i) {
            ExactPiece(pass.mesh, pass.tracker, pass.labels, pass.options).run(*pieces[i]);
          },
          tbb::simple_partitioner());
    });
  }

  double seconds_left(Index level_done, Index run_done, double seconds) override {
    return time_estimate_.seconds_left(level_done, run_done, seconds);
  }

 private:
  const SimplifyPlan& plan_;
  const int partition_levels_;  ///< the plan's levels but the global stage
  tbb::task_arena arena_;
  TimeEstimate time_estimate_;
};

}  // namespace

std::unique_ptr<PieceEngine> make_exact_engine(const SimplifyPlan& plan,
                                               const SimplifyOptions& options) {
  return std::make_unique<ExactEngine>(plan, options);
}

}  // namespace specsimp::detail
