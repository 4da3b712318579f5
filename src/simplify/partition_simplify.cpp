// The thesis's method: partitioned greedy L_evd simplification (chapter 3).
#include <specsimp/errors.h>
#include <specsimp/operators.h>
#include <specsimp/partition.h>
#include <specsimp/edit_mesh.h>
#include <specsimp/simplify.h>

#include "component_budget.h"
#include "exact/time_estimate.h"
#include "partition_work.h"
#include "progress.h"
#include "quadrics.h"
#include "baselines/baselines.h"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <numeric>
#include <thread>
#include <tuple>

namespace specsimp {
namespace {

using detail::PartitionWork;
using detail::compact_graph;
using detail::distribute;
using detail::run_exact_partition;
using detail::run_fast_partition;
using detail::TimeEstimate;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// Runs `work` on a helper thread (which enters the task arena) while the calling
/// thread calls `report` every `interval` seconds, until it returns false (cancelled:
/// the work then stops by itself): an exact engine's batch can run for minutes, and the
/// progress callbacks belong to the calling thread.
template <class Work, class Report>
void run_reporting(double interval, Work&& work, Report&& report) {
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  std::exception_ptr error;
  std::thread runner([&] {
    try {
      work();
    } catch (...) {
      error = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(mutex);
    done = true;
    finished.notify_one();
  });
  {
    std::unique_lock<std::mutex> lock(mutex);
    const auto period = std::chrono::duration<double>(std::max(interval, 0.01));
    bool reporting = true;
    while (!finished.wait_for(lock, period, [&] { return done; })) {
      if (!reporting) continue;
      lock.unlock();
      reporting = report();
      lock.lock();
    }
  }
  runner.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

namespace {

/// Sets reached_target and, when it was missed, the message saying why.
void finish_result(SimplifyResult& result) {
  result.reached_target = result.mesh.num_vertices() == result.target_vertices;
  if (!result.reached_target)
    result.message = "stopped at " + std::to_string(result.mesh.num_vertices()) +
                     " vertices (target " + std::to_string(result.target_vertices) +
                     "): no legal collapse is left (boundary rule, link condition, normal "
                     "flip, dihedral limit or input-surface fold refuses every remaining edge)";
}

}  // namespace

Index resolve_target(Index input_vertices, const SimplifyOptions& options) {
  Index target = options.target_vertices;
  if (target == 0 && options.ratio > 0.0)
    target = static_cast<Index>(std::llround(options.ratio * input_vertices));
  if (options.target_vertices < 0) throw ParameterError("target must be positive");
  if (!(options.ratio >= 0.0 && options.ratio < 1.0))
    throw ParameterError("ratio " + std::to_string(options.ratio) + " is not in (0, 1)");
  if (options.target_vertices == 0 && options.ratio == 0.0)
    throw ParameterError("no target: give a target vertex count or a ratio in (0, 1)");
  if (target <= 0) {
    char buffer[160];
    std::snprintf(buffer, sizeof buffer,
                  "ratio %g keeps no vertex of the %d (the smallest ratio for this mesh is %.3g)",
                  options.ratio, static_cast<int>(input_vertices), 0.5 / input_vertices);
    throw ParameterError(buffer);
  }
  if (target >= input_vertices)
    throw ParameterError("target " + std::to_string(target) + " is not below the input's " +
                         std::to_string(input_vertices) + " vertices");
  return target;
}

const std::vector<MethodInfo>& simplify_methods() {
  // k: 30 for Fast (measured better on every metric of bench/results/quality.md than 15,
  // including L_evd over the first 15), 15 for Exact (the thesis) and Lowpass (Lescoat et
  // al.'s setting). Partitions: 10000 vertices for Fast (its cost per collapse does not
  // grow with the partition), 200 for Exact (the thesis's: every trial collapse costs an
  // eigensolve of the partition).
  static const std::vector<MethodInfo> table = {
      {SimplifyMethod::Fast, "fast", "estimated eigenvalues on a tracked eigenbasis, priority queue",
       30, 10000},
      {SimplifyMethod::Exact, "partition", "the thesis: an exact eigensolve per trial collapse", 15,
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
  std::string names;
  for (const MethodInfo& m : simplify_methods()) {
    if (name == m.name) return m.method;
    names += (names.empty() ? "" : ", ") + std::string(m.name);
  }
  throw ParameterError("unknown method '" + name + "' (available: " + names + ")");
}

SimplifyResult simplify(const Mesh& input, const SimplifyOptions& options_in) {
  const auto t_start = Clock::now();
  SimplifyOptions options = options_in;
  const Index n_input = input.num_vertices();
  const MethodInfo& info = method_info(options.method);
  if (options.k == 0 && info.default_k > 0) {
    // The method's default, capped so that the mesh has 3k vertices (§3.1.1).
    options.k = std::max<int>(1, std::min<Index>(info.default_k, n_input / 3));
  } else if (options.k > 0 && 3 * static_cast<long>(options.k) > n_input) {
    throw ParameterError("k = " + std::to_string(options.k) + " needs a mesh of at least 3k = " +
                         std::to_string(3L * options.k) + " vertices (thesis 3.1.1); this one has " +
                         std::to_string(n_input) + " (use k <= " +
                         std::to_string(std::max<Index>(1, n_input / 3)) + ")");
  }
  const MeshStats stats = mesh_stats(input);
  if (!stats.manifold)
    throw InputError(describe_non_manifold(stats) +
                     " (vertex indices are 0-based after dropping unreferenced vertices)");
  if (!stats.oriented)
    throw InputError("mesh is not consistently oriented (orient_consistently() can repair it)");
  if (options.k < 0) throw ParameterError("k must be at least 1");
  if (options.exact.similar < 0) throw ParameterError("similar collapses must be >= 0");
  if (options.exact.candidates < 1) throw ParameterError("candidates must be >= 1");
  if (options.partitions < 0) throw ParameterError("partitions must be >= 0");
  if (options.partitions > n_input)
    throw ParameterError(std::to_string(options.partitions) + " partitions requested for a mesh of " +
                         std::to_string(n_input) + " vertices");
  if (options.threads < 0) throw ParameterError("threads must be >= 0");
  if (options.vertices_per_partition < 0)
    throw ParameterError("vertices per partition must be >= 0");
  if (options.fast.placements.empty()) throw ParameterError("at least one placement is needed");
  for (double a : options.fast.placements)
    if (!(a >= 0.0 && a <= 1.0)) throw ParameterError("placements must lie in [0, 1]");
  if (!(options.fast.refresh_fraction > 0.0 && options.fast.refresh_fraction <= 1.0))
    throw ParameterError("refresh fraction must lie in (0, 1]");
  if (std::isnan(options.fast.placement_margin))
    throw ParameterError("placement margin must be a number");
  if (!std::isfinite(options.fast.global_stage))
    throw ParameterError("global stage factor must be a finite number");
  if (options.fast.global_k < 0) throw ParameterError("global k must be >= 0");
  if (!(options.fast.geometric_weight >= 0.0 && std::isfinite(options.fast.geometric_weight)))
    throw ParameterError("geometric weight must be a finite number >= 0");
  const Index n0 = input.num_vertices();
  const Index target = resolve_target(n0, options_in);

  SimplifyResult result;
  result.input_vertices = n0;
  result.target_vertices = target;
  result.k = options.k;
  detail::ProgressReporter reporter(options, n0, target, t_start);
  // Every report below that finds the run cancelled ends it here.
  auto report_or_stop = [&](SimplifyPhase phase, Index vertices, double seconds_left = -1) {
    if (!reporter.report(phase, vertices, seconds_left)) reporter.throw_if_cancelled();
  };
  auto finish = [&] {
    finish_result(result);
    result.seconds_total = seconds_since(t_start);
    reporter.set_level(0, 0);
    reporter.complete();
    report_or_stop(SimplifyPhase::Finishing, result.mesh.num_vertices(), 0.0);
  };
  report_or_stop(SimplifyPhase::Preparing, n0);

  if (options.method != SimplifyMethod::Fast && options.method != SimplifyMethod::Exact) {
    if (options.method == SimplifyMethod::Qem)
      detail::simplify_qem(input, target, options, reporter, result);
    else if (options.method == SimplifyMethod::Lowpass)
      detail::simplify_lowpass(input, target, options, reporter, result);
    else
      detail::simplify_uniform(input, target, options, reporter, result);
    finish();
    return result;
  }

  EditMesh mesh(input);
  ProjectionTracker tracker(n0);
  detail::QuadricField quadrics;
  if (options.method == SimplifyMethod::Fast && options.fast.geometric_weight > 0.0)
    quadrics = detail::QuadricField(input, options.fast.geometric_weight);
  const Index floor = 3 * options.k;  // §3.1.1: at least 3k vertices per partition

  // Partitions and levels (§3.1.1-3.1.2).
  const int per_part = options.vertices_per_partition > 0 ? options.vertices_per_partition
                                                          : info.vertices_per_partition;
  int p = options.partitions > 0
              ? options.partitions
              : std::max<int>(1, static_cast<int>(std::lround(double(n0) / per_part)));
  p = std::clamp<int>(p, 1, std::max<Index>(1, n0 / std::max<Index>(1, floor)));
  // Global stage (fast engine, partitioned meshes): the partitions stop at
  // global_stage x target, and one partition over the whole mesh (one per component),
  // with global_k eigenvalues, takes it to the target, so that the low spectrum of the
  // whole mesh (not only each partition's) is what the last collapses keep.
  const bool global_stage =
      options.method == SimplifyMethod::Fast && p > 1 && options.fast.global_stage > 1.0;
  const Index stage_target =
      global_stage ? std::clamp<Index>(static_cast<Index>(std::llround(options.fast.global_stage * target)),
                                       target, n0 - 1)
                   : target;
  SimplifyOptions global_options = options;
  if (global_stage) {
    global_options.k = options.fast.global_k > 0
                           ? options.fast.global_k
                           : std::clamp<int>(static_cast<int>(target / kGlobalVerticesPerEigenvalue),
                                             options.k, kGlobalMaxK);
    global_options.k = std::max<int>(1, std::min<Index>(global_options.k, target / 3));
  }
  result.global_k = global_stage ? global_options.k : 0;
  int levels = 1;
  while ((p >> (levels - 1)) > 1 && static_cast<Index>(p >> (levels - 1)) * floor > stage_target)
    ++levels;
  const int coarsest = std::max(1, p >> (levels - 1));

  const int threads = options.threads > 0 ? options.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);

  const int planned_levels = levels + (global_stage ? 1 : 0);
  reporter.set_level(0, planned_levels);
  report_or_stop(SimplifyPhase::Partitioning, n0);
  auto t0 = Clock::now();
  std::vector<Index> alive_ids;
  const PartitionHierarchy hierarchy =
      hierarchical_partition(compact_graph(mesh, alive_ids), coarsest, levels);
  // The input has no dead vertices, so hierarchy labels are indexed by kernel vertex.
  SPECSIMP_ASSERT(static_cast<Index>(alive_ids.size()) == mesh.vertex_capacity(),
                  "input kernel has dead vertices");
  result.seconds_partition += seconds_since(t0);

  // Components (issue 12 item 8): partitions are split by component and each
  // component's collapses are budgeted by its share of the area (component_targets).
  Index num_components = 0;
  const std::vector<Index> component = component_labels(input, &num_components);
  const int C = static_cast<int>(num_components);
  std::vector<double> component_area(static_cast<size_t>(C), 0.0);
  if (C > 1) {
    const Eigen::VectorXd mass = barycentric_mass(input);
    for (Index v = 0; v < n0; ++v) component_area[component[v]] += mass[v];
  }
  auto component_goals = [&](const std::vector<Index>& alive_per, Index total) {
    return C > 1 ? detail::component_targets(component_area, alive_per, total) : std::vector<Index>{total};
  };

  // Collapses counted while partitions run (progress), and the exact engine's time
  // estimate.
  std::atomic<Index> collapsed{0};
  TimeEstimate time_estimate(options.exact.similar);
  auto level_target = [&](int parts, bool last, Index goal) {
    return last ? goal : std::max(goal, static_cast<Index>(parts) * floor);
  };

  // Extra levels when the planned ones cannot reach the target: re-partition the
  // current mesh with half as many parts, down to one.
  int level = 0;
  int parts_now = hierarchy.parts[0];
  Index alive = n0;
  bool global_done = false;
  while (alive > target) {
    bool final_stage = global_stage && !global_done && alive <= stage_target;
    const bool planned = !final_stage && level < levels;
    if (!final_stage && !planned && parts_now <= 1) {
      if (!global_stage || global_done) break;  // already tried the whole mesh as one partition
      final_stage = true;
    }
    const Index level_goal = final_stage ? target : stage_target;
    const SimplifyOptions& level_options = final_stage ? global_options : options;
    const SimplifyPhase phase = final_stage ? SimplifyPhase::GlobalStage : SimplifyPhase::Collapsing;
    reporter.set_level(level, std::max(planned_levels, level + 1));
    if (level > 0) report_or_stop(SimplifyPhase::Partitioning, alive);
    t0 = Clock::now();
    std::vector<Index> ids;  // alive kernel vertices, the graph's vertices
    const Graph g = compact_graph(mesh, ids);
    int parts = 0;
    std::vector<int> part_of;  // per graph vertex
    if (final_stage) {
      parts = 1;
      part_of.assign(ids.size(), 0);
      global_done = true;
    } else if (planned) {
      parts = hierarchy.parts[level];
      part_of.resize(ids.size());
      for (size_t i = 0; i < ids.size(); ++i) part_of[i] = hierarchy.labels[level][ids[i]];
    } else {
      parts = std::max(1, parts_now / 2);
      part_of = partition_graph(g, parts);
    }
    parts_now = parts;
    // Pieces: the partitions split by component (the partitions themselves with one).
    int pieces = parts;
    std::vector<int> piece_component(static_cast<size_t>(parts), 0);
    if (C > 1) {
      std::vector<long> key(ids.size());
      for (size_t i = 0; i < ids.size(); ++i) key[i] = long(part_of[i]) * C + component[ids[i]];
      std::vector<long> keys = key;
      std::sort(keys.begin(), keys.end());
      keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
      for (size_t i = 0; i < ids.size(); ++i)
        part_of[i] = static_cast<int>(std::lower_bound(keys.begin(), keys.end(), key[i]) - keys.begin());
      pieces = static_cast<int>(keys.size());
      piece_component.resize(keys.size());
      for (size_t j = 0; j < keys.size(); ++j) piece_component[j] = static_cast<int>(keys[j] % C);
    }
    std::vector<int> labels(static_cast<size_t>(mesh.vertex_capacity()), -1);
    for (size_t i = 0; i < ids.size(); ++i) labels[ids[i]] = part_of[i];
    const auto adjacency = part_adjacency(g, part_of, pieces);
    const auto batches = color_batches(adjacency);
    result.seconds_partition += seconds_since(t0);

    LevelReport report;
    report.partitions = pieces;
    report.k = level_options.k;
    report.global = final_stage;
    report.batches = static_cast<int>(batches.size());
    report.vertices_before = alive;
    const bool last = planned ? level == levels - 1 : true;
    report.target = level_target(parts, last || final_stage, level_goal);
    if (options.method == SimplifyMethod::Exact) {
      double later = 0;  // the planned levels after this one
      Index from = report.target;
      for (int l = level + 1; l < levels; ++l) {
        const Index to = level_target(hierarchy.parts[l], l == levels - 1, level_goal);
        later += time_estimate.units(hierarchy.parts[l], from, to);
        from = to;
      }
      time_estimate.start_level(parts, alive, report.target, later);
    }
    const Index collapsed_before = collapsed.load();
    const auto t_level = Clock::now();

    std::vector<PartitionWork> works(static_cast<size_t>(pieces));
    for (int i = 0; i < pieces; ++i) works[i].id = i;
    std::vector<int> slot_of(static_cast<size_t>(mesh.vertex_capacity()), -1);
    for (Index v = 0; v < mesh.vertex_capacity(); ++v)
      if (mesh.vertex_alive(v)) {
        auto& verts = works[labels[v]].vertices;
        slot_of[v] = static_cast<int>(verts.size());
        verts.push_back(v);
      }
    for (auto& w : works) {
      w.slot_of = &slot_of;
      w.collapsed = &collapsed;
      w.stop = &reporter.stop_flag();
      if (!quadrics.empty()) w.quadrics = &quadrics;
    }
    for (Index f = 0; f < mesh.face_capacity(); ++f) {
      if (!mesh.face_alive(f)) continue;
      const auto& t = mesh.face(f);
      if (labels[t[0]] == labels[t[1]] && labels[t[1]] == labels[t[2]])
        works[labels[t[0]]].faces.push_back(f);
    }
    // Budgets by component: its goal at this level, the collapses its pieces share.
    std::vector<std::vector<PartitionWork*>> members(static_cast<size_t>(C));
    std::vector<PartitionWork*> all;
    std::vector<Index> component_alive(static_cast<size_t>(C), 0);
    for (auto& w : works) {
      w.alive = static_cast<Index>(w.vertices.size());
      members[piece_component[w.id]].push_back(&w);
      all.push_back(&w);
      component_alive[piece_component[w.id]] += w.alive;
      report.partition_sizes.push_back(w.alive);
    }
    const std::vector<Index> goal = component_goals(component_alive, report.target);
    const std::vector<Index> final_goal = component_goals(component_alive, target);
    for (auto& w : works) {
      // A component's only piece may go down to the component's own final goal.
      const int c = piece_component[w.id];
      w.floor = members[c].size() == 1 ? std::min(floor, final_goal[c]) : floor;
    }
    const Index needed = alive - report.target;
    for (int c = 0; c < C; ++c) distribute(members[c], component_alive[c] - goal[c]);
    // Collapses of this level so far (every collapse of either engine counts itself).
    auto collapses_done = [&] { return collapsed.load() - collapsed_before; };
    // During a batch (from the counter the workers update) or after one; false once
    // cancelled.
    auto report_progress = [&] {
      const Index done = collapses_done();
      const double seconds_left =
          options.method == SimplifyMethod::Exact
              ? time_estimate.seconds_left(done, collapsed.load(), seconds_since(t_start))
              : -1.0;
      return reporter.report(phase, report.vertices_before - done, seconds_left);
    };
    // Runs one pass of partitions, reporting while it runs; ends the run if cancelled.
    auto run_pass = [&](auto&& pass) {
      try {
        if (reporter.active())
          run_reporting(options.progress_seconds, pass, report_progress);
        else
          pass();
      } catch (const Cancelled&) {  // an eigensolve stopped by the cancellation
        if (!reporter.cancelled()) throw;
      }
      if (!report_progress()) reporter.throw_if_cancelled();  // false once cancelled
    };
    if (!report_progress()) reporter.throw_if_cancelled();

    // Fast engine, several partitions: first every partition at once, away from its
    // border (an interior-only pass touches nothing another partition reads), with the
    // share of its budget its interior holds; then the colour batches below finish the
    // borders and the rest. Same passes for any thread count: the output does not
    // depend on it.
    if (options.method == SimplifyMethod::Fast && pieces > 1) {
      std::vector<Index> full_budget(works.size());
      for (size_t i = 0; i < works.size(); ++i) {
        PartitionWork& w = works[i];
        full_budget[i] = w.budget;
        Index interior = 0;
        for (Index v : w.vertices) interior += detail::interior_vertex(mesh, labels, v);
        w.budget = w.alive > 0 ? w.budget * interior / w.alive : 0;
        w.interior_only = true;
      }
      run_pass([&] {
        arena.execute([&] {
          tbb::parallel_for(size_t(0), works.size(), [&](size_t i) {
            PartitionWork& w = works[i];
            if (w.done < w.budget) run_fast_partition(mesh, tracker, labels, level_options, w);
          }, tbb::simple_partitioner());
        });
      });
      for (size_t i = 0; i < works.size(); ++i) {
        works[i].budget = full_budget[i];
        works[i].interior_only = false;
        works[i].exhausted = false;
      }
    }

    // Rounds over the batches until the level's target is met or nobody can move.
    for (int round = 0; round < 64; ++round) {
      ++report.rounds;
      for (const auto& batch : batches) {
        auto run_batch = [&] {
          arena.execute([&] {
            tbb::parallel_for(size_t(0), batch.size(), [&](size_t i) {
              PartitionWork& w = works[batch[i]];
              if (w.done >= w.budget || w.exhausted) return;
              if (options.method == SimplifyMethod::Fast) {
                run_fast_partition(mesh, tracker, labels, level_options, w);
              } else {
                run_exact_partition(mesh, tracker, labels, options, w);
              }
            }, tbb::simple_partitioner());
          });
        };
        run_pass(run_batch);
      }
      const Index done = collapses_done();
      if (done >= needed) break;
      // Hand the remainder of stuck partitions to the others (§3.1.1): of the same
      // component first; at the last level then to any (the target comes before the
      // balance; an intermediate level's target is only a waypoint).
      for (auto& w : works) w.budget = w.done;
      Index given = 0;
      for (int c = 0; c < C; ++c) {
        Index left = component_alive[c] - goal[c];
        for (const PartitionWork* w : members[c]) left -= w->done;
        if (left > 0) given += distribute(members[c], left);
      }
      if (last && given < needed - done) given += distribute(all, needed - done - given);
      if (given == 0) break;
    }
    for (const auto& w : works) report.eigensolves += w.eigensolves;
    alive -= collapses_done();
    report.vertices_after = alive;
    report.seconds = seconds_since(t_level);
    result.eigensolves += report.eigensolves;
    result.seconds_simplify += report.seconds;
    result.levels.push_back(std::move(report));
    ++level;
  }

  reporter.set_level(0, 0);
  report_or_stop(SimplifyPhase::Finishing, alive);
  std::vector<Index> old_to_new;
  result.mesh = mesh.to_mesh(&old_to_new);
  result.P = tracker.matrix(old_to_new);
  finish();
  return result;
}

}  // namespace specsimp
