// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the simplify module: the level driver (level_driver.cpp).
#include <specsimp/mesh.h>
#include <specsimp/simplify.h>

#include <chrono>
#include <vector>

namespace specsimp::detail {

class PieceEngine;
class ProgressReporter;

/// Fast and Exact: runs the levels of `plan` (§3.1.2) on `input` with `engine` until
/// the target or until nothing can move; the mesh, P, the levels' reports and the
/// partitioning and simplification times into `result`. `options` has k resolved.
/// With `snapshots`: the run also stops at each of `stops` (descending, above the
/// target) and takes a snapshot of the mesh there (simplify_hierarchy()); the last
/// snapshot is the output.
void run_levels(const Mesh& input, const SimplifyPlan& plan, const SimplifyOptions& options,
                PieceEngine& engine, ProgressReporter& reporter,
                std::chrono::steady_clock::time_point t_start, SimplifyResult& result,
                const std::vector<Index>& stops = {},
                std::vector<HierarchyLevel>* snapshots = nullptr);

}  // namespace specsimp::detail
