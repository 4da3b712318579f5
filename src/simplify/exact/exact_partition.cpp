// SPDX-License-Identifier: GPL-3.0-or-later
// The thesis's engine on one partition (Algorithms 1 and 2, §3.1): every legal edge is
// scored by a trial collapse and an eigensolve of the partition, the best is collapsed,
// then `similar` more among the best `candidates` (§3.1.3), re-scored each time.
#include <specsimp/eigen.h>
#include <specsimp/operators.h>
#include <specsimp/spectral_distance.h>

#include <algorithm>
#include <tuple>
#include <utility>
#include <vector>

#include "../partition_work.h"

namespace specsimp::detail {
namespace {

struct Candidate {
  double cost;
  Index u, v;
  bool operator<(const Candidate& o) const {
    return std::tie(cost, u, v) < std::tie(o.cost, o.u, o.v);
  }
};

/// Runs Algorithms 1 (inner loop) and 2 on one partition. Touches only the partition's
/// vertices, the faces around them and their projection rows, so partitions that are
/// not neighbours run concurrently.
class PartitionSimplifier {
 public:
  PartitionSimplifier(EditMesh& mesh, ProjectionTracker& tracker, const std::vector<int>& labels,
                      const SimplifyOptions& options)
      : mesh_(mesh), tracker_(tracker), labels_(labels), options_(options) {}

  void run(PartitionWork& work) {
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
      commit(best[0].u, best[0].v);
      best.erase(best.begin());
      // x similar collapses among the best n, re-scored each time (§3.1.3).
      for (int i = 0; i < x && work.done < work.budget && work.alive > work.floor; ++i) {
        std::vector<std::pair<Index, Index>> pairs;
        for (const Candidate& c : best) pairs.emplace_back(c.u, c.v);
        std::vector<Candidate> rescored = score(pairs);
        if (rescored.empty()) break;
        const Candidate pick = *std::min_element(rescored.begin(), rescored.end());
        commit(pick.u, pick.v);
        best.erase(
            std::remove_if(best.begin(), best.end(),
                           [&](const Candidate& c) { return c.u == pick.u && c.v == pick.v; }),
            best.end());
      }
    }
  }

 private:
  bool inside(Index v) const { return labels_[v] == work_->id; }

  /// Edges with both ends in the partition, (u < v), in a deterministic order.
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

  /// Trial collapse of each legal edge, scored against Lambda_in, then undone.
  std::vector<Candidate> score(const std::vector<std::pair<Index, Index>>& pairs) {
    std::vector<Candidate> out;
    out.reserve(pairs.size());
    for (const auto& [u, v] : pairs) {
      if (work_->stopped()) return {};
      if (!mesh_.vertex_alive(u) || !mesh_.vertex_alive(v)) continue;
      if (mesh_.check_collapse(u, v, 0.5, options_.legality) != CollapseCheck::Legal) continue;
      const CollapseRecord rec = mesh_.collapse(u, v, 0.5);
      const Eigen::VectorXd lambda_out = spectrum();
      mesh_.undo(rec);
      const double cost = spectral_cost(options_.cost, work_->lambda_in, lambda_out);
      out.push_back({cost, u, v});
    }
    return out;
  }

  void commit(Index u, Index v) {
    const CollapseRecord rec = mesh_.collapse(u, v, 0.5);
    tracker_.apply(rec);
    work_->count_collapse();
  }

  /// First k eigenvalues of the Laplacian built on the partition's faces alone.
  Eigen::VectorXd spectrum() {
    const Mesh sub = detail::partition_submesh(mesh_, *work_, local_);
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
  PartitionWork* work_ = nullptr;
  std::vector<int> local_;
};

}  // namespace

void run_exact_partition(EditMesh& mesh, ProjectionTracker& tracker, const std::vector<int>& labels,
                         const SimplifyOptions& options, PartitionWork& work) {
  PartitionSimplifier(mesh, tracker, labels, options).run(work);
}

}  // namespace specsimp::detail
