// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the simplify module: the state of one piece at one level, shared by the
// level driver (level_driver.cpp) and the per-piece engines (piece_engine.h).
#include <specsimp/edit_mesh.h>
#include <specsimp/partition.h>
#include <specsimp/simplify.h>
#include <specsimp/spectral_distance.h>

#include <Eigen/Core>
#include <atomic>
#include <vector>

namespace specsimp::detail {

/// One piece at one level (a partition of the level, split by component): its vertices,
/// the faces entirely inside it, its budget of collapses and its reference spectrum
/// Lambda_in. What an engine keeps of its own between runs of a piece lives in the
/// engine (piece_engine.h).
struct PieceWork {
  int id = 0;
  std::vector<Index> vertices;  ///< sorted kernel indices (alive at level start)
  std::vector<Index> faces;     ///< faces with all three vertices in the piece
  /// Per kernel vertex: its index in its own piece's `vertices` (shared by all pieces of
  /// a level; null: looked up by binary search).
  const std::vector<int>* slot_of = nullptr;
  /// Eigenvalues this piece tracks (0: the level's SimplifyOptions::k), for an engine
  /// that honours it (PieceEngine::per_piece_k).
  int k = 0;
  Index alive = 0;         ///< alive vertices now
  Index floor = 0;         ///< never fewer vertices than this (3k)
  Index budget = 0;        ///< collapses asked of it so far (cumulative)
  /// A whole component of a mesh of several, other than the one of the largest area. Its
  /// budget (its area share) leaves it few vertices, and with merged vertices on the
  /// edges such a part shrinks (a coarse polyhedron inscribed in it), so the fast engine
  /// also tries the quadric's minimum off the edge there (FastPiece::estimate_candidate).
  bool small_part = false;
  Index done = 0;          ///< collapses performed
  bool exhausted = false;  ///< no legal collapse left
  bool has_reference = false;
  Eigen::VectorXd lambda_in;  ///< Algorithm 1: first k eigenvalues at the start
  long eigensolves = 0;
  /// Shared by the pieces of a run (null: none): the collapses of all pieces, read by
  /// the progress reports while they run, and the cancellation flag, checked before
  /// every collapse (and every trial collapse of the exact engine).
  std::atomic<Index>* collapsed = nullptr;
  const std::atomic<bool>* stop = nullptr;

  bool stopped() const { return stop && stop->load(std::memory_order_relaxed); }
  /// Counts one collapse of this piece.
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

/// The piece's own mesh: its alive faces with all three vertices inside, vertices
/// renumbered in order of first use. slot_to_local[i] is the local index of
/// work.vertices[i], or -1 when that vertex lies in no such face.
Mesh piece_submesh(const EditMesh& mesh, const PieceWork& work, std::vector<int>& slot_to_local);

/// The piece's spectral cost of `b` against the reference `a`: L_evd (Eq. 3.1) or
/// the L2 alternative, as SimplifyOptions::cost says.
inline double spectral_cost(SpectralCost cost, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return cost == SpectralCost::Levd ? levd(a, b) : l2_distance(a, b);
}

/// Graph on the alive vertices only; alive[i] is graph vertex i's kernel index.
Graph compact_graph(const EditMesh& mesh, std::vector<Index>& alive);

/// Shares `needed` collapses among pieces as equally as their capacities allow
/// (water filling, deterministic). Adds to each work's budget; returns what it gave.
Index distribute(const std::vector<PieceWork*>& works, Index needed);

}  // namespace specsimp::detail
