// SPDX-License-Identifier: GPL-3.0-or-later
// The level driver: the levels of partitions of the thesis's method (chapter 3), the
// collapses in the pieces of each level by one per-piece engine (piece_engine.h),
// batches of non-neighbouring pieces at a time (§3.1.4).
#include "level_driver.h"

#include <specsimp/edit_mesh.h>
#include <specsimp/errors.h>
#include <specsimp/operators.h>
#include <specsimp/partition.h>
#include <specsimp/simplify.h>

#include "component_budget.h"
#include "piece_engine.h"
#include "piece_work.h"
#include "progress.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <numeric>
#include <optional>
#include <thread>

namespace specsimp::detail {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

/// Runs `work` (an engine's pass) on a helper thread while the calling thread calls
/// `report` every `interval` seconds, until it returns false (cancelled: the work then
/// stops by itself): an exact engine's batch can run for minutes, and the progress
/// callbacks belong to the calling thread.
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

/// component_k(): a piece that is a whole component tracks this many times its
/// share of the mesh's eigenvalues.
constexpr double kComponentKMargin = 1.5;
/// ...and at least this many: its zero eigenvalue and the first nonzero ones (a sphere's
/// come three at a time). With many small components whose first eigenvalues are most
/// of the mesh's, at least k of its own would track eigenvalues far above the mesh's
/// (bench/quality.sh's many-component cases).
constexpr int kMinComponentK = 4;

/// How a level partitions the mesh: the plan's hierarchy, one partition (the global
/// stage; the whole-mesh level, SimplifyPlan::whole_mesh_from), or METIS again with half
/// the partitions of the level before (a level the plan did not have).
enum class LevelKind { Planned, Whole, Global, Extra };

/// The plan's partition levels: all but the whole-mesh level and the global stage.
int count_partition_levels(const SimplifyPlan& plan) {
  return static_cast<int>(std::count_if(plan.levels.begin(), plan.levels.end(),
                                        [](const PlannedLevel& l) { return !l.global && !l.whole; }));
}

/// `options` with a planned level's k, cost head and key weights.
SimplifyOptions level_options(const SimplifyOptions& options, const PlannedLevel& level) {
  SimplifyOptions o = options;
  o.k = level.k;
  o.fast.cost_head = level.cost_head;
  o.fast.step_weight = level.step_weight;
  o.fast.geometric_weight = level.geometric_weight;
  return o;
}

/// One level being run: its partitions split by component (the pieces), their work and
/// budgets, its report.
struct Level {
  LevelKind kind = LevelKind::Planned;
  const SimplifyOptions* options = nullptr;  ///< k of the level
  SimplifyPhase phase = SimplifyPhase::Collapsing;
  bool last = false;                             ///< the target comes before the balance
  /// Vertices the pieces' budgets aim at now: the level's target, or first a stop of the
  /// run above it (a hierarchy's snapshot), which comes before the balance too.
  Index aim = 0;
  int parts = 0;                                 ///< partitions of the whole mesh
  std::vector<int> labels;                       ///< per kernel vertex: its piece (-1: dead)
  std::vector<int> piece_component;              ///< per piece
  std::vector<std::vector<int>> batches;         ///< pieces by colour (§3.1.4)
  std::vector<int> slot_of;                      ///< per kernel vertex (PieceWork::slot_of)
  std::vector<PieceWork> works;                  ///< per piece
  std::vector<std::vector<PieceWork*>> members;  ///< per component
  std::vector<Index> component_alive, goal;      ///< per component
  Index collapsed_before = 0, needed = 0;
  LevelReport report;
};

/// The levels of a plan (§3.1.2), collapses in the pieces of each by one engine,
/// batches of non-neighbouring pieces in parallel (§3.1.4).
class LevelDriver {
 public:
  LevelDriver(const Mesh& input, const SimplifyPlan& plan, const SimplifyOptions& options,
              PieceEngine& engine, ProgressReporter& reporter, Clock::time_point t_start,
              SimplifyResult& result, const std::vector<Index>& stops,
              std::vector<HierarchyLevel>* snapshots)
      : input_(input),
        plan_(plan),
        options_(options),
        global_options_(options),
        whole_options_(options),
        engine_(engine),
        reporter_(reporter),
        t_start_(t_start),
        result_(result),
        mesh_(input),
        tracker_(input.num_vertices()),
        floor_(3 * plan.k),
        alive_(input.num_vertices()),
        partition_levels_(count_partition_levels(plan)),
        stops_(stops),
        snapshots_(snapshots) {
    for (Index v : options.keep) mesh_.set_locked(v);
    for (const PlannedLevel& l : plan.levels) {
      if (l.global) global_options_ = level_options(options, l);
      if (l.whole) whole_options_ = level_options(options, l);
    }
  }

  /// Runs levels until the target or until nothing can move; the mesh and P into the
  /// result.
  void run() {
    partition_hierarchy();
    find_components();
    while (alive_ > plan_.target) {
      const std::optional<LevelKind> kind = next_level();
      if (!kind) break;
      run_level(*kind);
      ++level_;
      take_passed_stops();
    }
    reporter_.set_level(0, 0);
    report_or_stop(reporter_, SimplifyPhase::Finishing, alive_);
    while (next_stop_ < stops_.size()) snapshot(stops_[next_stop_]);  // not reached
    engine_.finish(mesh_, component_, component_area_);
    std::vector<Index> old_to_new;
    result_.mesh = mesh_.to_mesh(&old_to_new);
    result_.P = tracker_.matrix(old_to_new);
    if (snapshots_) {
      HierarchyLevel last;
      last.target = plan_.target;
      last.mesh = result_.mesh;
      last.P = result_.P;
      last.P_step = snapshots_->empty() ? result_.P : tracker_.segment_matrix(old_to_new, stop_map_);
      last.reached_target = alive_ == plan_.target;
      snapshots_->push_back(std::move(last));
    }
  }

 private:
  /// The plan's partition levels, one METIS hierarchy of the input.
  void partition_hierarchy() {
    reporter_.set_level(0, static_cast<int>(plan_.levels.size()));
    report_or_stop(reporter_, SimplifyPhase::Partitioning, alive_);
    const auto t0 = Clock::now();
    std::vector<Index> alive_ids;
    hierarchy_ =
        hierarchical_partition(compact_graph(mesh_, alive_ids),
                               plan_.levels[partition_levels_ - 1].partitions, partition_levels_);
    // The input has no dead vertices, so hierarchy labels are indexed by kernel vertex.
    SPECSIMP_ASSERT(static_cast<Index>(alive_ids.size()) == mesh_.vertex_capacity(),
                    "input kernel has dead vertices");
    SPECSIMP_ASSERT(hierarchy_.parts.front() == plan_.partitions,
                    "hierarchy differs from the plan");
    result_.seconds_partition += seconds_since(t0);
    parts_now_ = hierarchy_.parts[0];
  }

  /// Components: partitions are split by component and each component's collapses are
  /// budgeted by its share of the area (component_targets).
  void find_components() {
    Index num_components = 0;
    component_ = component_labels(input_, &num_components);
    C_ = static_cast<int>(num_components);
    component_area_.assign(static_cast<size_t>(C_), 0.0);
    if (C_ > 1) {
      const Eigen::VectorXd mass = barycentric_mass(input_);
      for (Index v = 0; v < input_.num_vertices(); ++v) component_area_[component_[v]] += mass[v];
    }
    total_area_ = 0.0;
    for (double a : component_area_) total_area_ += a;
  }

  /// Several components: the eigenvalues a piece that is the whole component c tracks
  /// (in the global stage; at most the level's k before it). Of the mesh's first K
  /// (plan.global_k) about K A_c / A are c's (Weyl's law: below any bound a component
  /// has eigenvalues in proportion to its area); it tracks kComponentKMargin times
  /// that, at least kMinComponentK and at most K, rather than K of its own, most of
  /// which lie above the mesh's K-th.
  int component_k(int c) const {
    const int K = plan_.global_k;
    if (!(total_area_ > 0)) return K;
    const double share = kComponentKMargin * K * component_area_[c] / total_area_;
    return std::clamp(static_cast<int>(std::ceil(share)), std::min(kMinComponentK, K), K);
  }

  /// The component of the largest input area (the first of equal ones).
  int largest_component() const {
    return static_cast<int>(std::max_element(component_area_.begin(), component_area_.end()) -
                            component_area_.begin());
  }

  /// Per component: its share of `total` vertices (all of them with one component).
  std::vector<Index> component_goals(const std::vector<Index>& alive_per, Index total) const {
    return C_ > 1 ? component_targets(component_area_, alive_per, total)
                  : std::vector<Index>{total};
  }

  /// The next level: the global stage once the mesh reached its start, the whole-mesh
  /// level once the partitions reached its, the plan's levels, then levels of half as
  /// many partitions down to one, then the whole-mesh level and the global stage (if
  /// planned and not run); none when that is done too.
  std::optional<LevelKind> next_level() const {
    const bool global_left = plan_.global_stage && !global_done_;
    if (global_left && alive_ <= plan_.global_stage_from) return LevelKind::Global;
    if (whole_left() && alive_ <= plan_.whole_mesh_from) return LevelKind::Whole;
    if (level_ < partition_levels_) return LevelKind::Planned;
    if (parts_now_ > 1) return LevelKind::Extra;
    if (whole_left()) return LevelKind::Whole;
    if (global_left) return LevelKind::Global;
    return std::nullopt;
  }

  /// The vertices a level stops at.
  Index level_target(LevelKind kind) const {
    switch (kind) {
      case LevelKind::Planned: return plan_.levels[level_].target;
      case LevelKind::Global: return plan_.target;
      case LevelKind::Whole: return plan_.global_stage_from;
      case LevelKind::Extra: break;
    }
    return whole_left() ? plan_.whole_mesh_from : plan_.global_stage_from;
  }

  /// A whole-mesh level is planned and has not run.
  bool whole_left() const { return plan_.whole_mesh_from > 0 && !whole_done_; }

  void run_level(LevelKind kind) {
    Level l;
    l.kind = kind;
    l.options = kind == LevelKind::Global  ? &global_options_
                : kind == LevelKind::Whole ? &whole_options_
                                           : &options_;
    l.phase = kind == LevelKind::Global ? SimplifyPhase::GlobalStage : SimplifyPhase::Collapsing;
    l.last = kind != LevelKind::Planned || level_ == partition_levels_ - 1;
    reporter_.set_level(level_, std::max(static_cast<int>(plan_.levels.size()), level_ + 1));
    if (level_ > 0) report_or_stop(reporter_, SimplifyPhase::Partitioning, alive_);
    partition_level(l);
    l.report.partitions = static_cast<int>(l.piece_component.size());
    l.report.k = l.options->k.value_or(0);
    l.report.global = kind == LevelKind::Global;
    l.report.whole = kind == LevelKind::Whole;
    l.report.batches = static_cast<int>(l.batches.size());
    l.report.vertices_before = alive_;
    l.report.target = level_target(kind);
    engine_.start_level({level_, l.parts, static_cast<int>(l.piece_component.size()), alive_,
                         l.report.target, l.options->fast.geometric_weight.value_or(0.0)});
    l.collapsed_before = collapsed_.load();
    const auto t_level = Clock::now();
    l.aim = aim(l.report.target, alive_);
    make_works(l);
    if (!report_progress(l)) reporter_.throw_if_cancelled();
    if (engine_.interior_passes() && l.works.size() > 1) interior_pass(l);
    batch_rounds(l);
    // A stop within the level: the snapshot, then on with the same pieces (their
    // reference spectra and tracked eigenpairs) to the next aim. Stuck above it, the
    // level ends and the next one tries.
    while (l.aim > l.report.target && l.report.vertices_before - collapses_done(l) == l.aim) {
      snapshot(l.aim);
      l.aim = aim(l.report.target, l.aim);
      aim_at(l);
      hand_on(l, collapses_done(l));
      batch_rounds(l);
    }
    for (const auto& w : l.works) l.report.eigensolves += w.eigensolves;
    alive_ -= collapses_done(l);
    l.report.vertices_after = alive_;
    l.report.seconds = seconds_since(t_level);
    result_.eigensolves += l.report.eigensolves;
    result_.seconds_simplify += l.report.seconds;
    result_.levels.push_back(std::move(l.report));
  }

  /// The level's partitions, split by component into pieces, and their batches.
  void partition_level(Level& l) {
    const auto t0 = Clock::now();
    std::vector<Index> ids;  // alive kernel vertices, the graph's vertices
    const Graph g = compact_graph(mesh_, ids);
    std::vector<int> part_of;  // per graph vertex
    if (l.kind == LevelKind::Global || l.kind == LevelKind::Whole) {
      l.parts = 1;
      part_of.assign(ids.size(), 0);
      (l.kind == LevelKind::Global ? global_done_ : whole_done_) = true;
    } else if (l.kind == LevelKind::Planned) {
      l.parts = hierarchy_.parts[level_];
      part_of.resize(ids.size());
      for (size_t i = 0; i < ids.size(); ++i) part_of[i] = hierarchy_.labels[level_][ids[i]];
    } else {
      l.parts = std::max(1, parts_now_ / 2);
      part_of = partition_graph(g, l.parts);
    }
    parts_now_ = l.parts;
    const int pieces = split_by_component(ids, part_of, l.parts, l.piece_component);
    l.labels.assign(static_cast<size_t>(mesh_.vertex_capacity()), -1);
    for (size_t i = 0; i < ids.size(); ++i) l.labels[ids[i]] = part_of[i];
    l.batches = color_batches(part_adjacency(g, part_of, pieces));
    result_.seconds_partition += seconds_since(t0);
  }

  /// Renumbers `part_of` (per graph vertex `ids[i]`) into pieces, the partitions split
  /// by component (the partitions themselves with one component); returns their number.
  int split_by_component(const std::vector<Index>& ids, std::vector<int>& part_of, int parts,
                         std::vector<int>& piece_component) const {
    piece_component.assign(static_cast<size_t>(parts), 0);
    if (C_ <= 1) return parts;
    std::vector<long> key(ids.size());
    for (size_t i = 0; i < ids.size(); ++i) key[i] = long(part_of[i]) * C_ + component_[ids[i]];
    std::vector<long> keys = key;
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    for (size_t i = 0; i < ids.size(); ++i)
      part_of[i] =
          static_cast<int>(std::lower_bound(keys.begin(), keys.end(), key[i]) - keys.begin());
    piece_component.resize(keys.size());
    for (size_t j = 0; j < keys.size(); ++j) piece_component[j] = static_cast<int>(keys[j] % C_);
    return static_cast<int>(keys.size());
  }

  /// Every piece's vertices, inner faces and floor; the level's collapses shared among
  /// the pieces of each component by its goal.
  void make_works(Level& l) {
    const size_t pieces = l.piece_component.size();
    l.works.resize(pieces);
    for (size_t i = 0; i < pieces; ++i) l.works[i].id = static_cast<int>(i);
    l.slot_of.assign(static_cast<size_t>(mesh_.vertex_capacity()), -1);
    for (Index v = 0; v < mesh_.vertex_capacity(); ++v)
      if (mesh_.vertex_alive(v)) {
        auto& verts = l.works[l.labels[v]].vertices;
        l.slot_of[v] = static_cast<int>(verts.size());
        verts.push_back(v);
      }
    for (auto& w : l.works) {
      w.slot_of = &l.slot_of;
      w.collapsed = &collapsed_;
      w.stop = &reporter_.stop_flag();
    }
    for (Index f = 0; f < mesh_.face_capacity(); ++f) {
      if (!mesh_.face_alive(f)) continue;
      const auto& t = mesh_.face(f);
      if (l.labels[t[0]] == l.labels[t[1]] && l.labels[t[1]] == l.labels[t[2]])
        l.works[l.labels[t[0]]].faces.push_back(f);
    }
    // Budgets by component: its goal at this level, the collapses its pieces share.
    l.members.assign(static_cast<size_t>(C_), {});
    l.component_alive.assign(static_cast<size_t>(C_), 0);
    for (auto& w : l.works) {
      w.alive = static_cast<Index>(w.vertices.size());
      l.members[l.piece_component[w.id]].push_back(&w);
      l.component_alive[l.piece_component[w.id]] += w.alive;
      l.report.partition_sizes.push_back(w.alive);
    }
    aim_at(l);
    const std::vector<Index> final_goal = component_goals(l.component_alive, plan_.target);
    const int largest = largest_component();
    for (auto& w : l.works) {
      // A component's only piece may go down to the component's own final goal.
      const int c = l.piece_component[w.id];
      w.floor = l.members[c].size() == 1 ? std::min(floor_, final_goal[c]) : floor_;
      // Several components (an engine with a k per piece): a piece that is a whole
      // component tracks its share of the mesh's eigenvalues at every level, not k of
      // its own, most of which lie far above the mesh's (and weigh most in L_evd, so
      // their errors would be bought with its first ones'). The global stage's pieces
      // are all whole components, and its k is global_k, which component_k() never
      // exceeds.
      if (C_ > 1 && engine_.per_piece_k() && l.members[c].size() == 1)
        w.k = std::min(component_k(c), l.options->k.value_or(0));
      w.small_part = C_ > 1 && l.members[c].size() == 1 && c != largest;
      l.report.partition_k.push_back(w.k > 0 ? w.k : l.options->k.value_or(0));
    }
    for (int c = 0; c < C_; ++c) distribute(l.members[c], l.component_alive[c] - l.goal[c]);
  }

  /// The next stop of the run when it lies above `target` and below `alive`, the
  /// vertices alive now; else `target`.
  Index aim(Index target, Index alive) const {
    if (next_stop_ < stops_.size() && stops_[next_stop_] > target && stops_[next_stop_] < alive)
      return stops_[next_stop_];
    return target;
  }

  /// The level's goals and collapses needed for its aim (l.aim).
  void aim_at(Level& l) const {
    l.goal = component_goals(l.component_alive, l.aim);
    l.needed = l.report.vertices_before - l.aim;
  }

  /// After a level: the stops it reached at its end (its target was one) or passed.
  void take_passed_stops() {
    while (next_stop_ < stops_.size() && alive_ <= stops_[next_stop_]) snapshot(stops_[next_stop_]);
  }

  /// A snapshot at the stop `target` (the next one): the mesh as finish() would leave
  /// it now, P from the input and from the snapshot before.
  void snapshot(Index target) {
    ++next_stop_;
    if (!snapshots_) return;
    EditMesh mesh = mesh_;  // finish() may move vertices (the area shares)
    engine_.finish(mesh, component_, component_area_);
    std::vector<Index> old_to_new;
    HierarchyLevel s;
    s.target = target;
    s.mesh = mesh.to_mesh(&old_to_new);
    s.reached_target = s.mesh.num_vertices() == target;
    s.P = tracker_.matrix(old_to_new);
    s.P_step = snapshots_->empty() ? s.P : tracker_.segment_matrix(old_to_new, stop_map_);
    snapshots_->push_back(std::move(s));
    tracker_.start_segment();
    stop_map_ = std::move(old_to_new);
  }

  /// Collapses of this level so far (every collapse of an engine counts itself).
  Index collapses_done(const Level& l) const { return collapsed_.load() - l.collapsed_before; }

  /// During a batch (from the counter the workers update) or after one; false once
  /// cancelled.
  bool report_progress(const Level& l) {
    const Index done = collapses_done(l);
    const double seconds_left =
        engine_.seconds_left(done, collapsed_.load(), seconds_since(t_start_));
    return reporter_.report(l.phase, l.report.vertices_before - done, seconds_left);
  }

  /// Runs the engine on the pieces `chosen(i)` of `indices` in parallel, reporting while
  /// it runs; ends the run if cancelled.
  template <class Chosen>
  void run_pass(Level& l, const std::vector<int>& indices, bool interior_only, Chosen&& chosen) {
    PiecePass pass{mesh_, tracker_, l.labels, *l.options, interior_only, {}};
    for (int i : indices)
      if (chosen(l.works[i])) pass.pieces.push_back(&l.works[i]);
    auto run = [&] { engine_.run_pass(pass); };
    try {
      if (reporter_.active())
        run_reporting(options_.progress_seconds, run, [&] { return report_progress(l); });
      else
        run();
    } catch (const Cancelled&) {  // an eigensolve stopped by the cancellation
      if (!reporter_.cancelled()) throw;
    }
    if (!report_progress(l)) reporter_.throw_if_cancelled();  // false once cancelled
  }

  /// An engine with interior-only passes, several pieces: first every piece at once,
  /// away from its border (an interior-only pass touches nothing another piece reads),
  /// with the share of its budget its interior holds; then the colour batches finish
  /// the borders and the rest. Same passes for any thread count: the output does not
  /// depend on it.
  void interior_pass(Level& l) {
    std::vector<Index> full_budget(l.works.size());
    for (size_t i = 0; i < l.works.size(); ++i) {
      PieceWork& w = l.works[i];
      full_budget[i] = w.budget;
      Index interior = 0;
      for (Index v : w.vertices) interior += interior_vertex(mesh_, l.labels, v);
      w.budget = w.alive > 0 ? w.budget * interior / w.alive : 0;
    }
    std::vector<int> every(l.works.size());
    std::iota(every.begin(), every.end(), 0);
    run_pass(l, every, true, [](const PieceWork& w) { return w.done < w.budget; });
    for (size_t i = 0; i < l.works.size(); ++i) {
      l.works[i].budget = full_budget[i];
      l.works[i].exhausted = false;
    }
  }

  /// Rounds over the batches until the level's target is met or nobody can move.
  void batch_rounds(Level& l) {
    for (int round = 0; round < kMaxRounds; ++round) {
      ++l.report.rounds;
      for (const auto& batch : l.batches)
        run_pass(l, batch, false,
                 [](const PieceWork& w) { return w.done < w.budget && !w.exhausted; });
      const Index done = collapses_done(l);
      if (done >= l.needed || hand_on(l, done) == 0) break;
    }
  }

  /// Hands the remainder of stuck pieces to the others (§3.1.1): of the same component
  /// first; at the last level then to any (the target comes before the balance; an
  /// intermediate level's target is only a waypoint). Returns the collapses given.
  Index hand_on(Level& l, Index done) {
    for (auto& w : l.works) w.budget = w.done;
    Index given = 0;
    for (int c = 0; c < C_; ++c) {
      Index left = l.component_alive[c] - l.goal[c];
      for (const PieceWork* w : l.members[c]) left -= w->done;
      if (left > 0) given += distribute(l.members[c], left);
    }
    if ((l.last || l.aim > l.report.target) && given < l.needed - done) {
      std::vector<PieceWork*> all;
      for (auto& w : l.works) all.push_back(&w);
      given += distribute(all, l.needed - done - given);
    }
    return given;
  }

  /// Rounds over a level's batches at most.
  static constexpr int kMaxRounds = 64;

  const Mesh& input_;
  const SimplifyPlan& plan_;
  const SimplifyOptions& options_;  ///< k resolved
  SimplifyOptions global_options_;  ///< the global stage's (its planned level's k and key)
  SimplifyOptions whole_options_;   ///< the whole-mesh level's: k, the one-partition key
  PieceEngine& engine_;
  ProgressReporter& reporter_;
  const Clock::time_point t_start_;
  SimplifyResult& result_;
  EditMesh mesh_;
  ProjectionTracker tracker_;
  const Index floor_;  ///< §3.1.1: at least 3k vertices per partition
  Index alive_;
  const int partition_levels_;  ///< the plan's levels but the whole-mesh level and global stage
  PartitionHierarchy hierarchy_;
  std::vector<Index> component_;  ///< per input vertex
  int C_ = 1;
  std::vector<double> component_area_;
  double total_area_ = 0.0;  ///< sum of component_area_
  /// Collapses counted while pieces run (progress).
  std::atomic<Index> collapsed_{0};
  int level_ = 0;  ///< levels run so far
  const std::vector<Index>& stops_;            ///< descending, above the target
  std::vector<HierarchyLevel>* snapshots_;     ///< null: no snapshot is kept
  size_t next_stop_ = 0;                       ///< stops_ passed so far
  std::vector<Index> stop_map_;                ///< to_mesh()'s map at the last snapshot
  int parts_now_ = 0;
  bool global_done_ = false;
  bool whole_done_ = false;
};

}  // namespace

void run_levels(const Mesh& input, const SimplifyPlan& plan, const SimplifyOptions& options,
                PieceEngine& engine, ProgressReporter& reporter, Clock::time_point t_start,
                SimplifyResult& result, const std::vector<Index>& stops,
                std::vector<HierarchyLevel>* snapshots) {
  LevelDriver(input, plan, options, engine, reporter, t_start, result, stops, snapshots).run();
}

}  // namespace specsimp::detail
