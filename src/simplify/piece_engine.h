// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the simplify module: what the level driver (level_driver.cpp) asks of a
// per-piece engine. The driver partitions, budgets and hands on; an engine collapses in
// the pieces of a pass and schedules them on its own threads, so the driver never
// knows which engine it runs.
#include <specsimp/edit_mesh.h>
#include <specsimp/simplify.h>

#include <memory>
#include <vector>

#include "piece_work.h"

namespace specsimp::detail {

/// The pieces of one pass and what they share. The pieces are not neighbours, or the
/// pass is interior-only: no piece writes what another reads, so they run at the same
/// time and the output does not depend on the threads.
struct PiecePass {
  EditMesh& mesh;
  ProjectionTracker& tracker;
  const std::vector<int>& labels;  ///< per kernel vertex: its piece (-1: dead)
  const SimplifyOptions& options;  ///< the level's (k resolved)
  /// Collapse only edges whose ends have all their neighbours inside the piece
  /// (PieceEngine::interior_passes).
  bool interior_only = false;
  std::vector<PieceWork*> pieces;
};

/// A level as it starts (PieceEngine::start_level).
struct LevelStart {
  int level = 0;     ///< its index among the levels run
  int parts = 0;     ///< partitions of the whole mesh
  int pieces = 0;    ///< the partitions split by component
  Index alive = 0;   ///< vertices at its start
  Index target = 0;  ///< vertices it stops at
  double geometric_weight = 0.0;  ///< the fast engine's FastOptions::geometric_weight here
};

/// A per-piece engine: collapses in every piece of a pass until its budget is met, its
/// floor reached or no legal collapse is left (PieceWork::exhausted), touching only the
/// piece's vertices, the faces around them and their projection rows.
class PieceEngine {
 public:
  virtual ~PieceEngine() = default;

  /// Whether the engine runs interior-only passes (PiecePass::interior_only): the
  /// driver then runs every piece of a level at once, away from its border, before the
  /// colour batches.
  virtual bool interior_passes() const { return false; }
  /// Whether it honours PieceWork::k: a piece that is a whole component then tracks its
  /// share of the mesh's eigenvalues rather than the level's k.
  virtual bool per_piece_k() const { return false; }

  /// A level starts (before its pieces' work is made).
  virtual void start_level(const LevelStart& level) { (void)level; }
  /// Runs the pieces of `pass` until each ended; returns when all have. Exceptions of a
  /// piece are rethrown (the first one) once the others ended.
  virtual void run_pass(const PiecePass& pass) = 0;
  /// The engine's estimate of the seconds left after `level_done` collapses of the
  /// current level, `run_done` of the run, `seconds` since the run started (negative:
  /// none).
  virtual double seconds_left(Index level_done, Index run_done, double seconds) {
    (void)level_done, (void)run_done, (void)seconds;
    return -1.0;
  }
  /// After the last level, before the output is taken from `mesh`. `component` labels
  /// the input's vertices by connected component, `component_area` holds their input
  /// areas.
  virtual void finish(EditMesh& mesh, const std::vector<Index>& component,
                      const std::vector<double>& component_area) {
    (void)mesh, (void)component, (void)component_area;
  }
};

/// The thesis's engine (exact/exact_engine.cpp, Algorithms 1-2): trial collapses scored
/// by eigensolves, the pieces of a pass on TBB's workers (plan.threads).
std::unique_ptr<PieceEngine> make_exact_engine(const SimplifyPlan& plan,
                                               const SimplifyOptions& options);

/// The fast engine (fast/fast_engine.cpp): Rayleigh-Ritz and first-order eigenvalue
/// estimates on each piece's tracked eigenbasis. The pieces of a pass take turns on
/// plan.threads threads, and the threads with no piece left help a running one.
/// `options` resolved (step and geometric weights).
std::unique_ptr<PieceEngine> make_fast_engine(const Mesh& input, const SimplifyPlan& plan,
                                              const SimplifyOptions& options);

}  // namespace specsimp::detail
