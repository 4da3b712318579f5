// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the fast engine: one run of one piece (fast_piece.cpp), and what the
// engine (fast_engine.cpp) keeps of a piece between its runs.
#include <specsimp/edit_mesh.h>
#include <specsimp/simplify.h>

#include <vector>

#include "../piece_work.h"

namespace specsimp::detail {

class QuadricField;
class TeamBoard;

/// What the fast engine keeps of a piece between its runs at one level.
struct FastPieceState {
  /// The piece's area when PieceWork::lambda_in was taken (the scale-invariant key,
  /// FastOptions::scale_invariant).
  double area_in = 0.0;
};

/// How one run of a piece goes.
struct FastRun {
  /// Collapse only edges whose ends have all their neighbours inside (such passes run
  /// every piece of a level at once).
  bool interior_only = false;
  /// Return at the next refresh of the eigenbasis rather than refresh; the next run
  /// starts with that refresh, so the collapses are the same as in one run. A pass of
  /// several pieces gives the thread to the next piece there, which balances the
  /// threads' work (pieces do not share what they read).
  bool yield_at_refresh = false;
  /// Where the piece posts its team (spin_team.h) for the pass's threads that have no
  /// piece left, and how many of them it takes (null or 0: none).
  TeamBoard* board = nullptr;
  int team_capacity = 0;
  /// The run's vertex quadrics, merged at every collapse, with a geometric term
  /// (SimplifyOptions::geometric_weight; null: none).
  QuadricField* quadrics = nullptr;
};

/// Collapses in `work` until its budget is met, its floor reached or no legal collapse
/// is left (exhausted), or until its next refresh when `how` says to yield there.
/// Returns true when it yielded: run it again (with the same `state`) to go on.
bool run_fast_piece(EditMesh& mesh, ProjectionTracker& tracker, const std::vector<int>& labels,
                    const SimplifyOptions& options, PieceWork& work, FastPieceState& state,
                    const FastRun& how);

}  // namespace specsimp::detail
