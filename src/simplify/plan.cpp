// SPDX-License-Identifier: GPL-3.0-or-later
// simplify()'s first steps: the table of methods, the checks of the input and the
// options, and the plan they resolve into (partitions, levels, global stage).
#include <specsimp/errors.h>
#include <specsimp/operators.h>
#include <specsimp/options.h>
#include <specsimp/simplify.h>

#include <tbb/info.h>

#include "polish.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace specsimp {
namespace {

/// The method's default k, capped so that the mesh has 3k vertices (§3.1.1), or the
/// explicit k, which needs them.
int resolve_k(Index n, const SimplifyOptions& options, const MethodInfo& info) {
  if (!options.k)
    return info.default_k > 0 ? std::max<int>(1, std::min<Index>(info.default_k, n / 3)) : 0;
  const int k = *options.k;
  if (3 * static_cast<long>(k) > n)
    throw ParameterError("k = " + std::to_string(k) +
                         " needs a mesh of at least 3k = " + std::to_string(3L * k) +
                         " vertices (thesis 3.1.1); this one has " + std::to_string(n) +
                         " (use k <= " + std::to_string(std::max<Index>(1, n / 3)) + ")");
  return k;
}

/// InputError unless `input` is manifold and consistently oriented; its statistics.
MeshStats check_input(const Mesh& input) {
  const MeshStats stats = mesh_stats(input);
  if (!stats.manifold)
    throw InputError(describe_non_manifold(stats) +
                     " (vertex indices are 0-based after dropping unreferenced vertices)");
  if (!stats.oriented)
    throw InputError("mesh is not consistently oriented (orient_consistently() can repair it)");
  check_laplacian_defined(input);
  return stats;
}

/// ParameterError for options out of range (every method's engine options are checked,
/// used or not) or partitions more than the mesh's vertices.
void check_options(Index n, const SimplifyOptions& options) {
  check_simplify_options(options);
  if (options.partitions && *options.partitions > n)
    throw ParameterError(std::to_string(*options.partitions) +
                         " partitions requested for a mesh of " + std::to_string(n) + " vertices");
}

/// ParameterError unless every SimplifyOptions::keep entry is a vertex of the input and
/// the distinct ones are at most the target.
void check_keep(Index n, Index target, const std::vector<Index>& keep) {
  for (Index v : keep)
    if (v < 0 || v >= n)
      throw ParameterError("keep: vertex " + std::to_string(v) + " is out of range [0, " +
                           std::to_string(n) + ")");
  std::vector<Index> distinct = keep;
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  if (static_cast<Index>(distinct.size()) > target)
    throw ParameterError("keep: " + std::to_string(distinct.size()) +
                         " vertices to keep, more than the target of " + std::to_string(target) +
                         " vertices");
}

/// FastOptions::step_weight's automatic value on one partition (bench/results/
/// quality-small.md: the one-partition cases against 0 and 1). Partitioned meshes use 0.
constexpr double kOnePartitionStepWeight = 2.0;

/// FastOptions::geometric_weight's automatic values. On one partition the key at the
/// input's scale (FastOptions::scale_invariant) keeps much of the shape itself, so the
/// geometric term weighs less there (the choice among 0, 10, 30, 100 and 300 is recorded
/// in bench/results and the changelog).
constexpr double kOnePartitionGeometricWeight = 30.0;
constexpr double kPartitionedGeometricWeight = 300.0;

/// The global stage's start on partitioned meshes: no later than when a partition holds
/// this many vertices...
constexpr Index kGlobalStagePartitionVertices = 1000;
/// ...unless that is more than this many vertices over the whole mesh.
constexpr Index kGlobalStageMaxStart = 20000;

/// The fast engine with the automatic partition count runs targets of at most this share
/// of a one-component input on one partition: there the partitions' local spectra choose
/// most of the collapses, and the whole mesh's low spectrum is lost (bench/results/
/// quality-sweep.md, "One partition for strong reductions"; 1.5 %, not 1 %, so that a
/// target of "1 %" rounded up is one). From 2.5 % the partitions' plan keeps ‖C‖_D better
/// (the same section); with several components its global stage, one piece per
/// component, keeps their first eigenvalues better. On an input above
/// FastOptions::one_partition_vertices (one partition's eigenbasis and factorizations
/// grow with the mesh it starts on) the share is of that bound, and the partitions take
/// the input down to it first (the whole-mesh level).
constexpr double kOnePartitionMaxTargetShare = 0.015;

/// FastOptions::global_k, or target / 20 within [k, 100] (partitioned), or 2k (one
/// partition: the final stage; a strong reduction's one partition, which the partitioned
/// plan's global stage would otherwise have finished, the larger of the two); at most
/// target / 3, at least 1. (target / 20 on every one-partition mesh, where it is more than
/// 2k from a target of 1,200, costs L_evd 1-15 there: bench/results/quality-sweep.md,
/// "One partition for strong reductions".)
int global_stage_k(const SimplifyPlan& plan, const FastOptions& fast, bool one_partition,
                   bool strong) {
  const int per_target = std::clamp<int>(
      static_cast<int>(plan.target / kGlobalVerticesPerEigenvalue), plan.k, kGlobalMaxK);
  const int k = fast.global_k        ? *fast.global_k
                : !one_partition     ? per_target
                : strong             ? std::max(2 * plan.k, per_target)
                                     : 2 * plan.k;
  return std::max<int>(1, std::min<Index>(k, plan.target / 3));
}

/// Fast and Exact: the partitions, the levels (§3.1.1-3.1.2), the whole-mesh level and
/// the global stage.
void plan_levels(SimplifyPlan& plan, const SimplifyOptions& options, const MethodInfo& info,
                 Index components) {
  const Index n = plan.input_vertices;
  const Index floor = 3 * plan.k;  // §3.1.1: at least 3k vertices per partition
  plan.vertices_per_partition =
      options.vertices_per_partition.value_or(info.vertices_per_partition);
  int p = options.partitions
              ? *options.partitions
              : std::max<int>(
                    1, static_cast<int>(std::lround(double(n) / plan.vertices_per_partition)));
  // A strong reduction: one partition over the whole mesh, from the input or, on an
  // input above one_partition_vertices, from that many vertices (the whole-mesh level).
  const Index one_from = std::min<Index>(n, options.fast.one_partition_vertices);
  const bool strong = plan.method == SimplifyMethod::Fast && !options.partitions &&
                      !options.vertices_per_partition && components == 1 && p > 1 &&
                      static_cast<double>(plan.target) <=
                          kOnePartitionMaxTargetShare * static_cast<double>(one_from);
  if (strong && one_from == n) p = 1;
  p = std::clamp<int>(p, 1, std::max<Index>(1, n / std::max<Index>(1, floor)));
  // Global stage (fast engine, partitioned meshes): the partitions stop at
  // global_stage x target, and one partition over the whole mesh (one per component),
  // with global_k eigenvalues, takes it to the target, so that the low spectrum of the
  // whole mesh (not only each partition's) is what the last collapses keep.
  // On one partition, the final stage: the same, from final_stage x target, with more
  // eigenvalues than the level tracks and a key weighted toward the first of them. After
  // a whole-mesh level, the final stage of one partition.
  const bool one = p == 1;
  bool whole = strong && !one;
  const bool one_key = one || whole;  // the stage after the partition levels: one partition's
  const double factor = one_key ? options.fast.final_stage : options.fast.global_stage;
  plan.global_stage = plan.method == SimplifyMethod::Fast && factor > 1.0;
  Index stage_from = static_cast<Index>(std::llround(factor * plan.target));
  // On partitions of the automatic count the global stage also starts before a partition
  // holds fewer than kGlobalStagePartitionVertices vertices: below that, a partition's k
  // eigenpairs say little of the whole mesh's low spectrum (bench/results/quality-sweep.md:
  // strong reductions, where partitions ended far below that). The start stays at most
  // kGlobalStageMaxStart: a larger whole-mesh stage takes the partitions' parallel work.
  // Partitions the caller counted (SimplifyOptions::partitions) keep global_stage alone.
  if (!one_key && !options.partitions)
    stage_from = std::max(stage_from,
                          std::min<Index>(p * kGlobalStagePartitionVertices, kGlobalStageMaxStart));
  // After a whole-mesh level the final stage likewise starts no later than at
  // kGlobalStageMaxStart vertices (at most half of one_from): the eigenvalues beyond the
  // level's k drift less (bench/results/quality-large.md, "The final stage from 20,000
  // vertices"). So does a strong reduction's final stage on the input's one partition
  // when it tracks kGlobalMaxK eigenvalues; one of fewer keeps 3 x target, where the
  // earlier start cost ‖C‖_D (bench/results/quality-sweep.md, "The final stage's start").
  const int stage_k = global_stage_k(plan, options.fast, one_key, strong);
  if (whole || (strong && stage_k >= kGlobalMaxK))
    stage_from = std::max(stage_from, std::min<Index>(kGlobalStageMaxStart, one_from / 2));
  plan.global_stage_from =
      plan.global_stage ? std::clamp<Index>(stage_from, plan.target, n - 1) : plan.target;
  // A final stage that starts at or above one_from leaves the whole-mesh level nothing.
  whole = whole && plan.global_stage_from < one_from;
  plan.whole_mesh_from = whole ? one_from : 0;
  plan.global_k = plan.global_stage ? stage_k : 0;
  // The key's weights: one partition's on a one-partition mesh, and on the whole-mesh
  // level and the final stage after it.
  double stage_step = 0.0, stage_geometric = 0.0;
  if (plan.method == SimplifyMethod::Fast) {
    auto step = [&](bool one_partition) {
      return options.fast.step_weight.value_or(one_partition ? kOnePartitionStepWeight : 0.0);
    };
    auto geometric = [&](bool one_partition) {
      return options.fast.geometric_weight.value_or(
          one_partition ? kOnePartitionGeometricWeight : kPartitionedGeometricWeight);
    };
    plan.step_weight = step(one);
    plan.geometric_weight = geometric(one);
    stage_step = step(one_key);
    stage_geometric = geometric(one_key);
  }
  const Index partitions_stop = whole ? plan.whole_mesh_from : plan.global_stage_from;
  int levels = 1;
  while ((p >> (levels - 1)) > 1 &&
         static_cast<Index>(p >> (levels - 1)) * floor > partitions_stop)
    ++levels;
  const int coarsest = std::max(1, p >> (levels - 1));
  for (int l = 0; l < levels; ++l) {
    PlannedLevel level;
    level.partitions = coarsest << (levels - 1 - l);
    level.target = l == levels - 1 ? partitions_stop
                                   : std::max(partitions_stop, level.partitions * floor);
    level.k = plan.k;
    level.step_weight = plan.step_weight;
    level.geometric_weight = plan.geometric_weight;
    plan.levels.push_back(level);
  }
  plan.partitions = plan.levels.front().partitions;
  if (whole) {
    PlannedLevel level;
    level.partitions = 1;
    level.target = plan.global_stage_from;
    level.k = plan.k;
    level.whole = true;
    level.cost_head = options.fast.cost_head.value_or(0);
    level.step_weight = stage_step;
    level.geometric_weight = stage_geometric;
    plan.levels.push_back(level);
  }
  if (plan.global_stage) {
    const int head = options.fast.cost_head.value_or(one_key ? plan.k / 2 : 0);
    PlannedLevel level;
    level.partitions = 1;
    level.target = plan.target;
    level.k = plan.global_k;
    level.global = true;
    level.cost_head = std::min(head, plan.global_k);
    level.step_weight = stage_step;
    level.geometric_weight = stage_geometric;
    plan.levels.push_back(level);
  }
}

}  // namespace

Index resolve_target(Index input_vertices, const SimplifyOptions& options) {
  if (options.target_vertices && options.ratio)
    throw ParameterError("target and ratio: give one of them, not both");
  if (!options.target_vertices && !options.ratio)
    throw ParameterError("no target: give a target vertex count or a ratio in (0, 1)");
  Index target = 0;
  if (options.target_vertices) {
    target = *options.target_vertices;
    if (target < 1) throw ParameterError("target must be positive");
  } else {
    const double ratio = *options.ratio;
    if (!(ratio > 0.0 && ratio < 1.0))
      throw ParameterError("ratio " + std::to_string(ratio) + " is not in (0, 1)");
    target = static_cast<Index>(std::llround(ratio * input_vertices));
    if (target <= 0) {
      char buffer[160];
      std::snprintf(buffer, sizeof buffer,
                    "ratio %g keeps no vertex of the %d (the smallest ratio for this mesh is %.3g)",
                    ratio, static_cast<int>(input_vertices), 0.5 / input_vertices);
      throw ParameterError(buffer);
    }
  }
  if (target >= input_vertices)
    throw ParameterError("target " + std::to_string(target) + " is not below the input's " +
                         std::to_string(input_vertices) + " vertices");
  return target;
}

const std::vector<MethodInfo>& simplify_methods() {
  // k: 30 for Fast (better than 15 on every metric of bench/results/quality-*.md,
  // L_evd over the first 15 included), 15 for Exact (the thesis) and Lowpass (Lescoat et
  // al.'s setting). Partitions: 10000 vertices for Fast (its cost per collapse does not
  // grow with the partition), 200 for Exact (the thesis's: every trial collapse costs an
  // eigensolve of the partition).
  static const std::vector<MethodInfo> table = {
      {SimplifyMethod::Fast, "fast",
       "estimated eigenvalues on a tracked eigenbasis, priority queue", 30, 10000},
      {SimplifyMethod::Exact, "exact", "the thesis: an exact eigensolve per trial collapse", 15,
       200},
      {SimplifyMethod::Qem, "qem", "baseline: Garland-Heckbert plane quadrics, CGAL", 0, 0},
      {SimplifyMethod::Lowpass, "lowpass", "baseline: Lescoat et al. 2020, restricted eigenvectors",
       15, 0},
      {SimplifyMethod::Uniform, "uniform", "baseline: shortest edge first, midpoint", 0, 0},
  };
  return table;
}

const MethodInfo& method_info(SimplifyMethod method) {
  for (const MethodInfo& m : simplify_methods())
    if (m.method == method) return m;
  throw ParameterError("unknown method " + std::to_string(static_cast<int>(method)));
}

const char* method_name(SimplifyMethod method) { return method_info(method).name; }

SimplifyMethod method_from_name(const std::string& name) {
  if (name == "partition") return SimplifyMethod::Exact;  // the exact engine's former name
  std::string names;
  for (const MethodInfo& m : simplify_methods()) {
    if (name == m.name) return m.method;
    names += (names.empty() ? "" : ", ") + std::string(m.name);
  }
  throw ParameterError("unknown method '" + name + "' (available: " + names + ")");
}

SimplifyPlan plan_simplify(const Mesh& input, const SimplifyOptions& options) {
  const MethodInfo& info = method_info(options.method);
  SimplifyPlan plan;
  plan.method = options.method;
  plan.input_vertices = input.num_vertices();
  plan.k = resolve_k(plan.input_vertices, options, info);
  const MeshStats stats = check_input(input);
  check_options(plan.input_vertices, options);
  plan.target = resolve_target(plan.input_vertices, options);
  check_keep(plan.input_vertices, plan.target, options.keep);
  plan.polish_steps = detail::resolve_polish_steps(options, plan.input_vertices, plan.target);
  if (plan.polish_steps > 0 && plan.target > kPolishMaxVertices)
    throw ParameterError("polish: outputs of at most " + std::to_string(kPolishMaxVertices) +
                         " vertices (each step solves the output's eigenproblem); the "
                         "target is " + std::to_string(plan.target));
  plan.threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  if (info.vertices_per_partition > 0) plan_levels(plan, options, info, stats.components);
  return plan;
}

}  // namespace specsimp
