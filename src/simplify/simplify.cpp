// SPDX-License-Identifier: GPL-3.0-or-later
// simplify(): the plan (plan.cpp) run by a baseline or, for the thesis's method, by the
// level driver (level_driver.cpp) with the plan's per-piece engine, fast or exact.
#include <specsimp/errors.h>
#include <specsimp/simplify.h>

#include "baselines/baselines.h"
#include "level_driver.h"
#include "piece_engine.h"
#include "progress.h"

#include <Eigen/SparseCore>
#include <chrono>
#include <memory>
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
std::vector<Index> kept_indices(const Mesh& input, const SimplifyResult& result,
                                const std::vector<Index>& keep) {
  std::vector<Index> kept;
  if (keep.empty()) return kept;
  kept.reserve(keep.size());
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rows = result.P;
  for (Index i : keep) {
    // Every column of P lies in one row, with weight 1 when the vertex was kept.
    Index row = -1;
    for (Eigen::SparseMatrix<double>::InnerIterator it(result.P, i); it; ++it)
      if (it.value() == 1.0) row = static_cast<Index>(it.row());
    SPECSIMP_ASSERT(row >= 0 && rows.row(row).nonZeros() == 1, "a kept vertex was merged");
    SPECSIMP_ASSERT(result.mesh.V.row(row) == input.V.row(i), "a kept vertex was moved");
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

/// simplify() on a mesh at the library's scale (working_scale_exponent() 0).
SimplifyResult simplify_scaled(const Mesh& input, const SimplifyOptions& options) {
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
                         t_start, result);
      break;
  }
  finish_result(result, !options.keep.empty());
  result.kept = kept_indices(input, result, options.keep);
  result.seconds_total = seconds_since(t_start);
  reporter.set_level(0, 0);
  reporter.complete();
  detail::report_or_stop(reporter, SimplifyPhase::Finishing, result.mesh.num_vertices(), 0.0);
  return result;
}

}  // namespace

SimplifyResult simplify(const Mesh& input, const SimplifyOptions& options) {
  const int e = working_scale_exponent(input);
  if (e == 0) return simplify_scaled(input, options);
  Mesh scaled = input;
  scale_by_power_of_two(scaled, e);
  SimplifyResult result = simplify_scaled(scaled, options);
  scale_by_power_of_two(result.mesh, -e);
  return result;
}

}  // namespace specsimp
