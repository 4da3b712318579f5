// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the simplify module: the state of one partition at one level, shared by
// the exact (thesis) and the fast per-partition engines.
#include <specsimp/edit_mesh.h>
#include <specsimp/partition.h>
#include <specsimp/simplify.h>
#include <specsimp/spectral_distance.h>

#include <Eigen/Core>
#include <atomic>
#include <vector>

namespace specsimp::detail {

class QuadricField;
class TeamBoard;

/// One partition at one level: its vertices, the faces entirely inside it, its
/// budget of collapses and its reference spectrum Lambda_in.
struct PartitionWork {
  int id = 0;
  std::vector<Index> vertices;  ///< sorted kernel indices (alive at level start)
  std::vector<Index> faces;     ///< faces with all three vertices in the partition
  /// Per kernel vertex: its index in its own partition's `vertices` (shared by all
  /// partitions of a level; null: looked up by binary search).
  const std::vector<int>* slot_of = nullptr;
  /// Fast engine: collapse only edges whose ends have all their neighbours inside
  /// (such passes run every partition of a level at once).
  bool interior_only = false;
  /// Fast engine: return at the next refresh of the eigenbasis (setting `yielded`) rather
  /// than refresh; the next run starts with that refresh, so the collapses are the same
  /// as in one run. A pass of several pieces gives the thread to the next piece there,
  /// which balances the threads' work (pieces do not share what they read).
  bool yield_at_refresh = false;
  bool yielded = false;
  /// Fast engine: where it posts its team (spin_team.h) for the pass's threads that
  /// have no partition left, and how many of them it takes (null or 0: none).
  TeamBoard* board = nullptr;
  int team_capacity = 0;
  /// Eigenvalues this piece tracks (0: the level's SimplifyOptions::k).
  int k = 0;
  Index alive = 0;         ///< alive vertices now
  Index floor = 0;         ///< never fewer vertices than this (3k)
  Index budget = 0;        ///< collapses asked of it so far (cumulative)
  Index done = 0;          ///< collapses performed
  bool exhausted = false;  ///< no legal collapse left
  bool has_reference = false;
  Eigen::VectorXd lambda_in;  ///< Algorithm 1: first k eigenvalues at the start
  /// The partition's area when lambda_in was taken (the fast engine's scale-invariant
  /// key, FastOptions::scale_invariant).
  double area_in = 0.0;
  long eigensolves = 0;
  /// Shared by the partitions of a run (null: none): the collapses of all partitions,
  /// read by the progress reports while they run, and the cancellation flag, checked
  /// before every collapse (and every trial collapse of the exact engine).
  std::atomic<Index>* collapsed = nullptr;
  const std::atomic<bool>* stop = nullptr;
  /// Fast engine with a geometric term (SimplifyOptions::geometric_weight): the run's
  /// vertex quadrics, merged at every collapse (null: no geometric term).
  QuadricField* quadrics = nullptr;

  bool stopped() const { return stop && stop->load(std::memory_order_relaxed); }
  /// Counts one collapse of this partition.
  void count_collapse() {
    ++done;
    --alive;
    if (collapsed) collapsed->fetch_add(1, std::memory_order_relaxed);
  }
};

/// True when every neighbour of v has v's label: collapsing two such vertices of one
/// partition writes nothing any other partition reads (the interior-only pass).
inline bool interior_vertex(const EditMesh& mesh, const std::vector<int>& labels, Index v) {
  for (Index f : mesh.star(v))
    if (mesh.face_alive(f))
      for (Index w : mesh.face(f))
        if (labels[w] != labels[v]) return false;
  return true;
}

/// The partition's own mesh: its alive faces with all three vertices inside, vertices
/// renumbered in order of first use. slot_to_local[i] is the local index of
/// work.vertices[i], or -1 when that vertex lies in no such face.
Mesh partition_submesh(const EditMesh& mesh, const PartitionWork& work,
                       std::vector<int>& slot_to_local);

/// The partition's spectral cost of `b` against the reference `a`: L_evd (Eq. 3.1) or
/// the L2 alternative, as SimplifyOptions::cost says.
inline double spectral_cost(SpectralCost cost, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return cost == SpectralCost::Levd ? levd(a, b) : l2_distance(a, b);
}

/// Graph on the alive vertices only; alive[i] is graph vertex i's kernel index.
Graph compact_graph(const EditMesh& mesh, std::vector<Index>& alive);

/// Shares `needed` collapses among partitions as equally as their capacities allow
/// (water filling, deterministic). Adds to each work's budget; returns what it gave.
Index distribute(const std::vector<PartitionWork*>& works, Index needed);

/// The thesis's engine (exact/exact_partition.cpp): collapses in `work` until its
/// budget is met, its floor reached or no legal collapse is left (exhausted). Touches
/// only the partition's vertices, the faces around them and their projection rows, so
/// partitions that are not neighbours run concurrently.
void run_exact_partition(EditMesh& mesh, ProjectionTracker& tracker, const std::vector<int>& labels,
                         const SimplifyOptions& options, PartitionWork& work);

/// The fast engine (issue 5, fast/): Rayleigh-Ritz / first-order eigenvalue estimates on the
/// partition's tracked eigenbasis, a lazily updated priority queue, and the best of
/// several merged positions. Same contract as the exact engine.
void run_fast_partition(EditMesh& mesh, ProjectionTracker& tracker, const std::vector<int>& labels,
                        const SimplifyOptions& options, PartitionWork& work);

}  // namespace specsimp::detail
