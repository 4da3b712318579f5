// SPDX-License-Identifier: GPL-3.0-or-later
// simplify(): the plan (plan.cpp) run by a baseline or, for the thesis's method, by the
// level driver (level_driver.cpp) with the plan's per-piece engine, fast or exact.
#include <specsimp/errors.h>
#include <specsimp/simplify.h>

#include "baselines/baselines.h"
#include "eigen/early_eigenpairs.h"
#include "level_driver.h"
#include "own_part.h"
#include "piece_engine.h"
#include "polish.h"
#include "progress.h"
#include "simplify_internal.h"

#include <algorithm>
#include <Eigen/SparseCore>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace specsimp {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// Sets reached_target and, when it was missed, the message saying why (`locks`: some
/// vertices were kept, SimplifyOptions::keep).
void finish_result(SimplifyResult& result, bool locks) {
  result.reached_target = result.mesh.num_vertices() == result.target_vertices;
  if (!result.reached_target)
    result.message = "stopped at " + std::to_string(result.mesh.num_vertices()) +
                     " vertices (target " + std::to_string(result.target_vertices) +
                     "): no legal collapse is left (boundary rule, link condition, normal "
                     "flip, dihedral limit" +
                     (locks ? ", input-surface fold or a kept vertex" : " or input-surface fold") +
                     " refuses every remaining edge)";
}

/// SimplifyResult::kept: the output vertex of each kept input vertex, the row of P
/// that is e_i. Asserts what the engines promise of a kept vertex: that row is e_i and
/// the vertex is at its input position.
std::vector<Index> kept_indices(const Mesh& input, const Mesh& output,
                                const Eigen::SparseMatrix<double>& P,
                                const std::vector<Index>& keep) {
  std::vector<Index> kept;
  if (keep.empty()) return kept;
  kept.reserve(keep.size());
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rows = P;
  for (Index i : keep) {
    // Every column of P lies in one row, with weight 1 when the vertex was kept.
    Index row = -1;
    for (Eigen::SparseMatrix<double>::InnerIterator it(P, i); it; ++it)
      if (it.value() == 1.0) row = static_cast<Index>(it.row());
    SPECSIMP_ASSERT(row >= 0 && rows.row(row).nonZeros() == 1, "a kept vertex was merged");
    SPECSIMP_ASSERT(output.V.row(row) == input.V.row(i), "a kept vertex was moved");
    kept.push_back(row);
  }
  return kept;
}

/// The per-piece engine of a plan of the thesis's method.
std::unique_ptr<detail::PieceEngine> make_engine(const Mesh& input, const SimplifyPlan& plan,
                                                 const SimplifyOptions& resolved) {
  if (plan.method == SimplifyMethod::Fast) return detail::make_fast_engine(input, plan, resolved);
  return detail::make_exact_engine(plan, resolved);
}

/// simplify() on a mesh at the library's scale (working_scale_exponent() 0); with
/// `snapshots`, Fast and Exact also stop at `stops` (simplify_hierarchy()).
SimplifyResult simplify_scaled(const Mesh& input, const SimplifyOptions& options,
                               detail::EarlyEigenpairs* early,
                               const std::vector<Index>& stops = {},
                               std::vector<HierarchyLevel>* snapshots = nullptr) {
  const auto t_start = Clock::now();
  SimplifyResult result;
  result.plan = plan_simplify(input, options);
  const SimplifyPlan& plan = result.plan;
  result.input_vertices = plan.input_vertices;
  result.target_vertices = plan.target;
  result.k = plan.k;
  result.global_k = plan.global_k;
  SimplifyOptions resolved = options;
  resolved.k = plan.k;
  resolved.fast.step_weight = plan.step_weight;
  resolved.fast.geometric_weight = plan.geometric_weight;
  detail::ProgressReporter reporter(resolved, plan.input_vertices, plan.target, t_start);
  // A hierarchy's levels are not polished (simplify_hierarchy() refuses asked steps).
  if (snapshots) result.plan.polish_steps = 0;
  const int polish_steps = result.plan.polish_steps;
  // The polish's input eigenpairs: the caller's, or computed on a spare core meanwhile.
  std::optional<detail::EarlyEigenpairs> own_pairs;
  if (polish_steps > 0 && !early)
    early = &own_pairs.emplace(
        input, detail::polish_input_pairs(options.polish.k, plan.target, plan.input_vertices),
        detail::EarlyEigenpairs::worth(input, options.threads));
  detail::report_or_stop(reporter, SimplifyPhase::Preparing, plan.input_vertices);
  switch (plan.method) {
    case SimplifyMethod::Qem:
      detail::simplify_qem(input, plan.target, resolved, reporter, result);
      break;
    case SimplifyMethod::Lowpass:
      detail::simplify_lowpass(input, plan.target, resolved, reporter, result);
      break;
    case SimplifyMethod::Uniform:
      detail::simplify_uniform(input, plan.target, resolved, reporter, result);
      break;
    case SimplifyMethod::Fast:
    case SimplifyMethod::Exact:
      detail::run_levels(input, plan, resolved, *make_engine(input, plan, resolved), reporter,
                         t_start, result, stops, snapshots);
      break;
  }
  finish_result(result, !options.keep.empty());
  result.kept = kept_indices(input, result.mesh, result.P, options.keep);
  if (plan.method == SimplifyMethod::Fast || plan.method == SimplifyMethod::Exact) {
    result.moved_to_own_part = detail::move_to_own_parts(input, result.mesh, result.P, result.kept);
    if (snapshots)
      for (HierarchyLevel& l : *snapshots) {
        l.kept = kept_indices(input, l.mesh, l.P, options.keep);
        detail::move_to_own_parts(input, l.mesh, l.P, l.kept);
      }
  }
  if (polish_steps > 0) {
    const auto t_polish = Clock::now();
    const int needed = detail::polish_input_pairs(options.polish.k, result.mesh.num_vertices(),
                                                  input.num_vertices());
    // Those of a solve for as many as it needs (a solve for more differs in rounding).
    const EigenPairs* pairs = early->count() == needed ? early->pairs() : nullptr;
    result.polish_steps = detail::polish(input, result.mesh, polish_steps, options.polish,
                                         result.kept, options.threads, pairs, reporter);
    result.seconds_polish = seconds_since(t_polish);
  }
  result.seconds_total = seconds_since(t_start);
  reporter.set_level(0, 0);
  reporter.complete();
  detail::report_or_stop(reporter, SimplifyPhase::Finishing, result.mesh.num_vertices(), 0.0);
  return result;
}

/// simplify_scaled() of `input` brought to the library's working scale
/// (working_scale_exponent()); the output and the snapshots scaled back.
SimplifyResult simplify_at_working_scale(const Mesh& input, const SimplifyOptions& options,
                                         detail::EarlyEigenpairs* early = nullptr,
                                         const std::vector<Index>& stops = {},
                                         std::vector<HierarchyLevel>* snapshots = nullptr) {
  const int e = working_scale_exponent(input);
  if (e == 0) return simplify_scaled(input, options, early, stops, snapshots);
  Mesh scaled = input;
  scale_by_power_of_two(scaled, e);
  SimplifyResult result = simplify_scaled(scaled, options, early, stops, snapshots);
  scale_by_power_of_two(result.mesh, -e);
  if (snapshots)
    for (HierarchyLevel& l : *snapshots) scale_by_power_of_two(l.mesh, -e);
  return result;
}

}  // namespace

SimplifyResult simplify(const Mesh& input, const SimplifyOptions& options) {
  return simplify_at_working_scale(input, options);
}

namespace detail {
SimplifyResult simplify(const Mesh& input, const SimplifyOptions& options,
                        EarlyEigenpairs& input_pairs) {
  return simplify_at_working_scale(input, options, &input_pairs);
}
}  // namespace detail

HierarchyResult simplify_hierarchy(const Mesh& input, const std::vector<Index>& level_vertices,
                                   const SimplifyOptions& options) {
  if (options.target_vertices || options.ratio)
    throw ParameterError(
        "simplify_hierarchy: the levels are the targets; leave target_vertices and ratio unset");
  if (level_vertices.empty()) throw ParameterError("simplify_hierarchy: no level given");
  if (options.polish.steps.value_or(0) > 0)
    throw ParameterError("simplify_hierarchy: polish moves one output, not a hierarchy's levels");
  std::vector<Index> counts = level_vertices;
  std::sort(counts.begin(), counts.end(), std::greater<>());
  for (size_t i = 0; i < counts.size(); ++i) {
    if (counts[i] < 1 || counts[i] >= input.num_vertices())
      throw ParameterError("levels: " + std::to_string(counts[i]) +
                           " vertices is not in [1, " + std::to_string(input.num_vertices()) +
                           ") (the input has " + std::to_string(input.num_vertices()) + ")");
    if (i > 0 && counts[i] == counts[i - 1])
      throw ParameterError("levels: " + std::to_string(counts[i]) + " vertices given twice");
  }
  SimplifyOptions coarsest = options;
  coarsest.target_vertices = counts.back();
  HierarchyResult h;
  if (coarsest.method == SimplifyMethod::Fast || coarsest.method == SimplifyMethod::Exact) {
    const std::vector<Index> stops(counts.begin(), counts.end() - 1);
    h.run = simplify_at_working_scale(input, coarsest, nullptr, stops, &h.levels);
    SPECSIMP_ASSERT(h.levels.size() == counts.size(), "a hierarchy level is missing");
    return h;
  }
  // The baselines: one run per level, from the level before.
  h.levels.reserve(counts.size());  // `from` points into it
  const Mesh* from = &input;
  std::vector<Index> keep = options.keep;  // of the level before
  for (Index count : counts) {
    SimplifyOptions level = options;
    level.target_vertices = count;
    level.keep = keep;
    if (count >= from->num_vertices()) {  // the level before stopped above this one
      HierarchyLevel same;
      same.target = count;
      same.mesh = *from;
      same.P_step = Eigen::SparseMatrix<double>(from->num_vertices(), from->num_vertices());
      same.P_step.setIdentity();
      same.P = h.levels.empty() ? same.P_step : h.levels.back().P;
      same.reached_target = from->num_vertices() == count;
      same.kept = keep;
      h.levels.push_back(std::move(same));
      from = &h.levels.back().mesh;
      continue;
    }
    SimplifyResult r = simplify(*from, level);
    HierarchyLevel l;
    l.target = count;
    l.reached_target = r.reached_target;
    l.mesh = std::move(r.mesh);
    l.P_step = std::move(r.P);
    l.P = h.levels.empty() ? l.P_step : Eigen::SparseMatrix<double>(l.P_step * h.levels.back().P);
    l.kept = keep = r.kept;
    if (h.levels.empty()) {
      h.run = r;
    } else {
      h.run.eigensolves += r.eigensolves;
      h.run.seconds_partition += r.seconds_partition;
      h.run.seconds_simplify += r.seconds_simplify;
      h.run.seconds_total += r.seconds_total;
      h.run.reached_target = r.reached_target;
      h.run.message = r.message;
      h.run.target_vertices = r.target_vertices;
    }
    h.levels.push_back(std::move(l));
    from = &h.levels.back().mesh;
  }
  h.run.input_vertices = input.num_vertices();
  h.run.mesh = h.levels.back().mesh;
  h.run.P = h.levels.back().P;
  h.run.kept = h.levels.back().kept;
  return h;
}

}  // namespace specsimp
