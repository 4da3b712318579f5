// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file simplify.h
/// Spectrum-preserving simplification: the partition-based greedy L_evd method of the
/// thesis (chapter 3).

#include <specsimp/edit_mesh.h>
#include <specsimp/mesh.h>

#include <Eigen/SparseCore>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace specsimp {

/// Distance between a partition's eigenvalues before and after a trial collapse.
enum class SpectralCost {
  Levd,  ///< Eq. 3.1 (the thesis's choice)
  L2,    ///< sum of squared differences
};

/// Per-partition engine.
enum class SimplifyMethod {
  /// Default. Eigenvalues after a trial collapse estimated on the partition's tracked
  /// eigenbasis (first-order perturbation to rank, Rayleigh-Ritz on commit, exact
  /// refresh every `fast.refresh_fraction` of collapses), lazily updated priority queue,
  /// best merged position among `fast.placements`.
  Fast,
  /// The thesis exactly: every trial collapse is followed by an exact eigensolve
  /// (Algorithms 1 and 2), with x similar collapses among the best n.
  Exact,
  /// Baseline: Garland-Heckbert plane quadrics with optimal placement (CGAL), with P
  /// tracked through its collapses (weights of the closest point on the edge), guarded
  /// by CGAL's bounded-normal-change filter and `legality` rule 5 (input surface).
  Qem,
  /// Baseline: Lescoat et al. 2020, restricted eigenvectors F and Z = M^-1 L F scored
  /// by the local residual |P Z - M~^-1 L~ P F|^2 in the M~-norm, midpoint placement.
  /// Uses `k` (default 15) and `legality`.
  Lowpass,
  /// Baseline: shortest edge first, midpoint placement. Uses `legality`.
  Uniform,
};

/// One row of the table of methods, which drives the command line's and the Python
/// module's parsing, help and defaults, and simplify()'s defaults.
struct MethodInfo {
  SimplifyMethod method;
  const char* name;     ///< command-line name: "fast", "exact", "qem", "lowpass", "uniform"
  const char* summary;  ///< one line for help texts
  /// SimplifyOptions::k when it is automatic (lowered to #vertices / 3 on small meshes);
  /// 0: the method preserves no eigenvalues (k is not used).
  int default_k;
  /// SimplifyOptions::vertices_per_partition when it is automatic; 0: the method does
  /// not partition.
  int vertices_per_partition;
};

/// Every method, the default (Fast) first.
const std::vector<MethodInfo>& simplify_methods();
/// The table's row of `method`.
const MethodInfo& method_info(SimplifyMethod method);
/// Command-line name of a method (method_info(method).name).
const char* method_name(SimplifyMethod method);
/// Inverse of method_name, which also takes "partition", the exact engine's former name;
/// throws ParameterError for an unknown name.
SimplifyMethod method_from_name(const std::string& name);

/// What simplify() is doing when it reports progress (SimplifyOptions::progress).
enum class SimplifyPhase {
  Preparing,     ///< checking the input and the options, planning partitions and levels
  Partitioning,  ///< METIS and the colouring of a level
  Collapsing,    ///< collapses in the partitions of a level (SimplifyProgress::level)
  GlobalStage,   ///< the fast engine's last stage: one partition over the whole mesh
  Finishing,     ///< building the output mesh and P
};

/// Lower-case name of a phase: "preparing", "partitioning", "collapsing", "global stage",
/// "finishing".
const char* phase_name(SimplifyPhase phase);

/// A progress report. `fraction` is the share of the collapses done (never decreasing,
/// 1 when the output is built). The exact engine's `seconds_left` comes from a cost
/// model: a collapse in a partition of n vertices scores its ~3n edges with one
/// eigensolve each, O(n) apiece, shared by the 1 + `exact.similar` collapses of a sweep, so
/// a partition going from a to b vertices costs ~c (a^3 - b^3) / (1 + similar), c measured
/// on the sweeps so far (levels still to come included). The fast engine's is elapsed time x (1 - fraction) / fraction.
struct SimplifyProgress {
  SimplifyPhase phase = SimplifyPhase::Preparing;
  double fraction = 0;
  Index vertices = 0;          ///< vertices now
  Index target = 0;
  int level = 0;               ///< 0-based level of Collapsing and GlobalStage...
  int levels = 0;              ///< ...of this many planned (a run may add levels)
  double seconds_elapsed = 0;  ///< since simplify() started
  double seconds_left = -1;    ///< estimate; negative while unknown
};

/// Estimated run time above which a front end should suggest a faster setting (the
/// fast engine, or more partitions for the exact one).
constexpr double kSlowRunSeconds = 60.0;

/// Options of the fast engine (SimplifyMethod::Fast) alone. Ranges, help and the
/// automatic choices: simplify_option_table() (options.h); the defaults are these
/// initializers. An std::nullopt member is automatic: chosen per mesh by plan_simplify().
struct FastOptions {
  /// Merged positions tried, as alpha in u' = (1-alpha) u + alpha v. An edge at a kept
  /// vertex (SimplifyOptions::keep) is collapsed only into it, at 0 (it is then u):
  /// without 0 here, never.
  std::vector<double> placements = {0.5, 0.0, 1.0};
  /// Exact eigensolve again once the partition lost this fraction of its vertices since
  /// the last one: the tracked basis drifts from the true eigenvectors as the mesh changes.
  double refresh_fraction = 0.3;
  /// Enrich the restricted eigenbasis with the hat functions around the merged vertex
  /// (Schur-complement correction when ranking, enriched Rayleigh-Ritz when
  /// committing). Off: plain first-order estimates.
  bool local_correction = true;
  /// With local_correction: rank candidates by first-order estimates and compute the
  /// local correction only for a candidate that reaches the top of the queue (then
  /// queued again with its corrected cost): most candidates never reach the top.
  bool screening = true;
  /// With screening: a candidate reaching the top of the queue is corrected only at the
  /// placements whose screened marginal cost c satisfies
  /// c - c_best <= placement_margin * |c_best|; the others wait for the edge's next
  /// re-estimate. Negative: correct every placement.
  double placement_margin = 1.0;
  /// A pass over several partitions: each gives its thread to the next partition at
  /// each refresh of its eigenbasis and comes back to the end of the queue, so that at
  /// the pass's end no thread is left with a whole partition while the others wait.
  /// The next run starts with that very refresh: the same output either way.
  bool take_turns = true;
  /// Partitioned meshes: the partitions stop at global_stage x target vertices (with the
  /// automatic partition count, earlier when they hold 1,000 vertices each: p x 1,000
  /// vertices, at most 20,000), and one partition over the whole mesh takes it to the
  /// target, keeping the global low spectrum, which no partition sees. At most 1: no
  /// global stage.
  double global_stage = 2.0;
  /// One-partition meshes: the level stops at final_stage x target vertices and a
  /// final stage takes it to the target tracking more eigenvalues (global_k) with a key
  /// weighted toward the first ones (cost_head): the eigenvalues beyond the first k are
  /// what the functional map's quality rests on. A strong reduction's final stage starts
  /// no later than at 20,000 vertices (at most half the mesh it starts on) after a
  /// whole-mesh level, or when it tracks 100 eigenvalues. At most 1: none.
  double final_stage = 3.0;
  /// Strong reductions (a target of at most 1.5 % of the smaller of the input and this)
  /// of a one-component input with the automatic partition count: one partition over
  /// the whole mesh tracks its low spectrum from at most this many vertices, and an
  /// input above it is first brought down to it by partitions (SimplifyPlan::
  /// whole_mesh_from). One partition's eigenbasis and factorizations grow with the mesh
  /// it starts on: its time and memory follow this bound (bench/results/quality-sweep.md,
  /// "One partition for strong reductions").
  int one_partition_vertices = 250000;
  /// Eigenvalues of the global or the final stage. Automatic: on partitioned meshes
  /// target / 20 within [k, 100]; on one partition 2k (a strong reduction's: the larger of
  /// the two, SimplifyOptions::partitions); at most target / 3 either way.
  std::optional<int> global_k;
  /// Eigenvalues the key weighs by L_evd's own terms: each one beyond weighs its
  /// relative error as the last of them does, times cost_head / k (the tail's total
  /// weight about the head's), instead of L_evd's weight, which grows with the
  /// eigenvalue and lets a long tail outweigh the head. 0: none (plain L_evd).
  /// Automatic: k/2 in the final stage of a one-partition mesh, none elsewhere.
  std::optional<int> cost_head;
  /// Weight of the geometric term of a candidate's key, the plane-quadric error
  /// (Garland-Heckbert: area-weighted squared distances to the input faces the merged
  /// vertex stands for, and to planes through the boundary) of its placement, made
  /// scale-free by the input's area (error / A^2.5, an inverse length as L_evd is). The
  /// spectral cost sees only the first k eigenvalues; the shape keeps those beyond them
  /// and the functional map. 0: the spectral cost alone. Automatic: 300 on partitioned
  /// meshes, 30 on one partition, where the key at the input's scale (scale_invariant)
  /// keeps more of the shape itself.
  std::optional<double> geometric_weight;
  /// Weight of a candidate's own spectral change beside its marginal cost: the key is
  /// L(Lambda_in, Lambda') - L(Lambda_in, Lambda) + step_weight L(Lambda, Lambda') for
  /// the estimated spectrum Lambda' after the collapse (L: L_evd or L2, cost_head's
  /// weights). The marginal cost alone lets a collapse that seems to move the tracked
  /// spectrum back toward the input's look better than free, and the estimates err by
  /// about as much as such a move, so the queue would fill with promised repairs that
  /// are noise. The thesis's key is the step alone. 0: the marginal cost alone.
  /// Automatic: 2 on one-partition meshes, 0 on partitioned ones.
  std::optional<double> step_weight;
  /// Compare spectra at the scale of the input's area: the key weighs a partition's
  /// eigenvalues times its area over its area at the start, so a collapse that shrinks
  /// the surface is charged for what that does to the eigenvalues of the unit-area mesh,
  /// the scale the thesis evaluates at (chapter 4) and `specsimp eval` measures. false:
  /// the eigenvalues as they are.
  bool scale_invariant = true;
  /// Meshes of several components: the parts other than the one of the largest area
  /// (each a whole piece) also try the position that minimises the merged plane
  /// quadric, off the edge, as a last placement. A part of few vertices shrinks into an
  /// inscribed polyhedron with its merged vertices on the edges; off them it keeps more
  /// of its area and shape, which the mesh's unit-area spectrum and a closest-point map
  /// see (bench/results/heldout-components.md). Off: every merged vertex on its edge.
  bool part_optimum = true;
  /// Re-estimate every candidate of the partition after this many collapses (0: only
  /// those around each collapse, and at refreshes).
  int rescore_every = 0;
  /// Nonzero: every candidate's key is moved by a relative amount below kKeyJitter,
  /// fixed per edge, placement and seed, which breaks near-ties between collapses
  /// another way. The greedy order is a chain of such choices, so different seeds give
  /// different outputs of the same expected quality: benchmarks run several to tell a
  /// change of the engine from the spread of one run (bench/results/rule-noise.md).
  /// 0: the keys as they are.
  int key_seed = 0;
};

/// FastOptions::key_seed's relative change of a key, at most: far below the error of
/// the estimates the keys are made of.
inline constexpr double kKeyJitter = 1e-5;

/// Options of the thesis's exact engine (SimplifyMethod::Exact) alone.
struct ExactOptions {
  /// Similar collapses after each full sweep (x, §3.1.3) and the candidate set they are
  /// chosen from (n > 3x).
  int similar = 4;
  int candidates = 20;
};

/// The largest output the spectral polish (PolishOptions) moves: each of its steps solves
/// the output's first k + k/10 eigenpairs and factorizes one shifted operator per
/// eigenvector matched (bench/results/polish.md times it on outputs up to this size).
inline constexpr Index kPolishMaxVertices = 10000;

/// PolishOptions::steps unset: the polish runs this many steps where the engine's time
/// dwarfs its own, on strong reductions by the fast method: targets of at most this share
/// of the input's vertices (the share below which the fast engine runs one partition) and
/// at most kAutoPolishMaxTarget vertices (above it the polish gains the eigenvalues but
/// not the functional map), inputs of at most this many vertices (whose eigenpairs are
/// computed beside the engine; bench/results/polish.md).
inline constexpr int kAutoPolishSteps = 30;
inline constexpr double kAutoPolishMaxTargetShare = 0.015;
inline constexpr Index kAutoPolishMaxTarget = 2000;
inline constexpr Index kAutoPolishMaxInputVertices = 300000;

/// The spectral polish, after any method: gradient steps that move the output's
/// vertices, each within a ball of `max_move` times its mean edge length, to make the
/// functional map C = Phi~^T M~ P Phi (unit area, P the closest point of the input
/// surface, as `specsimp eval` computes it) orthonormal over the first `k` eigenvectors,
/// at k and at cuts 5 and 10 % below and 5 % above it, while the first k eigenvalues keep
/// (their squared relative errors weigh against the start's, the first 15 apart, the
/// rest six times as much). A step is taken only when that objective falls and no face
/// turns by 60 degrees or keeps less than a quarter of its area; kept vertices
/// (SimplifyOptions::keep) stay. It needs
/// the input's first k + k/20 eigenpairs (one eigensolve of the input) and outputs of at
/// most kPolishMaxVertices vertices (ParameterError otherwise); not for hierarchies
/// (simplify_hierarchy(): ParameterError). bench/results/polish.md measures it.
struct PolishOptions {
  /// Gradient steps; 0: no polish. Unset: kAutoPolishSteps on a strong reduction by the
  /// fast method (a target of at most kAutoPolishMaxTargetShare of the input's vertices
  /// and at most kAutoPolishMaxTarget, an input of at most kAutoPolishMaxInputVertices), none
  /// otherwise and none in a hierarchy (SimplifyPlan::polish_steps says which).
  std::optional<int> steps;
  /// Eigenvectors of the functional map it makes orthonormal; at most half the output's
  /// vertices (lowered to that).
  int k = 100;
  /// How far a vertex may move from where the method put it, in its mean edge lengths.
  double max_move = 0.1;
};

/// What simplify() is asked to do. Ranges and help: simplify_option_table() (options.h),
/// which check_simplify_options() checks; an std::nullopt member is automatic.
struct SimplifyOptions {
  SimplifyMethod method = SimplifyMethod::Fast;
  /// Vertices wanted in the output; or, instead, `ratio`: the fraction of the input's
  /// vertices to keep (one of the two).
  std::optional<Index> target_vertices;
  std::optional<double> ratio;
  /// Eigenvalues preserved per partition (the thesis's k). Automatic: the method's
  /// default (MethodInfo::default_k; Qem and Uniform use none), lowered to #vertices / 3
  /// on smaller meshes. An explicit k needs at least 3k vertices (ParameterError
  /// otherwise).
  std::optional<int> k;
  /// Partitions at the finest level (the thesis's p). Automatic: one per
  /// `vertices_per_partition` input vertices (at least 1); the fast engine with both
  /// automatic runs a target of at most 1.5 % of a one-component input of at most
  /// FastOptions::one_partition_vertices (250,000) vertices on one partition (the whole
  /// mesh's spectrum chooses every collapse); a larger input, with a target of at most
  /// 1.5 % of that bound, on its partitions down to the bound and on one partition from
  /// there (SimplifyPlan::whole_mesh_from).
  /// Lowered so that every partition has at least 3k vertices; more partitions than
  /// vertices is a ParameterError.
  std::optional<int> partitions;
  /// Automatic: the method's default (MethodInfo::vertices_per_partition).
  std::optional<int> vertices_per_partition;
  SpectralCost cost = SpectralCost::Levd;
  /// The fast engine's options (used by SimplifyMethod::Fast only).
  FastOptions fast;
  /// The exact engine's options (used by SimplifyMethod::Exact only).
  ExactOptions exact;
  /// Worker threads for the batches (§3.1.4); 0: all cores. With the fast engine, a
  /// thread left without a partition helps the partitions still running with their
  /// estimates (one partition, the global stage, the last of an odd count). The output
  /// does not depend on it.
  int threads = 0;
  /// Legality checks of every collapse (§3.1.5).
  LegalityOptions legality;
  /// Landmarks: vertices of the input that every method keeps, never removed and never
  /// moved (a collapse touching one keeps it in place, alpha 0: its row of P stays e_i);
  /// SimplifyResult::kept gives their output indices. Indices of simplify()'s input, in
  /// [0, #vertices); an index given twice is kept once (and listed twice in kept). At
  /// most the target's number of distinct vertices (ParameterError otherwise); a target
  /// the locks make unreachable ends with reached_target false. Not an option of the
  /// table (options.h): a list of vertices, set by `--keep FILE` and Python's keep=.
  std::vector<Index> keep;
  /// Progress and cancellation. Called on the calling thread, one call at a time: at
  /// every phase and level, after every batch and, while the fast or exact engine
  /// collapses (the work then runs on a helper thread), every `progress_seconds`. Return
  /// false to cancel: the engines stop within about `progress_seconds` (the exact
  /// engine: after the trial collapse under way) and simplify() throws Cancelled. An
  /// exception the callback throws cancels the same way and simplify() rethrows it. The
  /// baselines (Qem, Lowpass, Uniform) report at the start and the end only. The output
  /// does not depend on whether a callback is set.
  std::function<bool(const SimplifyProgress&)> progress;
  /// Seconds between progress calls while collapses run.
  double progress_seconds = 0.5;
  /// The spectral polish after simplifying (PolishOptions); off by default.
  PolishOptions polish;
};

/// One step of the multi-step simplification (§3.1.2).
struct LevelReport {
  int partitions = 0;
  int batches = 0;
  int rounds = 0;              ///< passes over the batches (>1 when remainders were handed on)
  Index vertices_before = 0;
  Index target = 0;            ///< intermediate target of this level
  Index vertices_after = 0;
  long eigensolves = 0;
  double seconds = 0;
  std::vector<Index> partition_sizes;  ///< vertices per partition at the start
  int k = 0;                   ///< eigenvalues preserved per partition in this level
  /// Eigenvalues each partition tracks: k, except on a mesh of several components with
  /// the fast engine, where a piece that is a whole component tracks its share of the
  /// mesh's (FastOptions::global_k times its share of the area, 1.5 times over, at
  /// least 4; at most k before the global stage; k when no global stage runs, as its
  /// global_k is the share's reference). The global stage's pieces are all whole
  /// components.
  std::vector<int> partition_k;
  bool global = false;         ///< the fast engine's global stage (one partition, global_k)
  bool whole = false;          ///< the fast engine's whole-mesh level (SimplifyPlan::whole_mesh_from)
};

/// One level of a SimplifyPlan.
struct PlannedLevel {
  /// Partitions of the whole mesh (LevelReport::partitions counts them after the split
  /// by component, so it is more on a mesh of several components).
  int partitions = 0;
  Index target = 0;     ///< intermediate target: the vertices the level stops at
  int k = 0;            ///< eigenvalues preserved per partition
  bool global = false;  ///< the fast engine's global or final stage (one partition, global_k)
  /// The fast engine's whole-mesh level (SimplifyPlan::whole_mesh_from): one partition,
  /// k, the one-partition key.
  bool whole = false;
  int cost_head = 0;    ///< FastOptions::cost_head resolved (0: plain L_evd)
  /// The fast engine's key at this level: FastOptions::step_weight and geometric_weight
  /// resolved (0 without the fast engine).
  double step_weight = 0.0;
  double geometric_weight = 0.0;
};

/// What simplify() does with an input and options, the defaults resolved
/// (plan_simplify()).
struct SimplifyPlan {
  SimplifyMethod method = SimplifyMethod::Fast;
  Index input_vertices = 0;
  Index target = 0;
  int k = 0;  ///< eigenvalues preserved per partition (0: the method preserves none)
  /// Fast and Exact: partitions of the finest level, levels.front().partitions. The
  /// requested p (SimplifyOptions::partitions, or its automatic count, one for strong
  /// reductions) is lowered to at most #vertices / 3k, then to c 2^(L-1) for L partition
  /// levels of c, 2c, 4c, ... partitions (c = p / 2^(L-1) rounded down). 0: the method
  /// does not partition.
  int partitions = 0;
  int vertices_per_partition = 0;  ///< the resolved default (0: the method does not partition)
  /// Fast and Exact: the partition levels (§3.1.2), finest first, each with half the
  /// partitions of the one before, their number L the smallest for which p / 2^(L-1)
  /// partitions (rounded down) of 3k vertices hold at most global_stage_from vertices
  /// (whole_mesh_from when set), or are one; then the whole-mesh level if planned, then
  /// the global stage if one runs. A level's target is global_stage_from
  /// (whole_mesh_from) for the last partition level, 3k per partition (at least that)
  /// for the others.
  /// A run may differ (SimplifyResult::levels says what ran): once the partition levels
  /// reach whole_mesh_from the whole-mesh level starts, and once the mesh holds
  /// global_stage_from vertices the global stage; when they stop above it (no legal
  /// collapse left within the partitions) the run adds levels of half as many
  /// partitions (partitioned again), down to one, then the whole-mesh level and the
  /// global stage if planned.
  /// The baselines: empty.
  std::vector<PlannedLevel> levels;
  /// The fast engine on more than one partition with FastOptions::global_stage > 1 (the
  /// global stage), or on one with FastOptions::final_stage > 1 (the final stage).
  bool global_stage = false;
  /// Vertices at which the partition levels stop: round(global_stage x target) (at
  /// least min(partitions x 1,000, 20,000) with the automatic partition count), or
  /// round(final_stage x target) on one partition and after a whole-mesh level (there, and
  /// on a strong reduction's one partition whose final stage tracks 100 eigenvalues, at
  /// least min(20,000, half the mesh it starts on); the whole-mesh level stops there), within
  /// [target, #vertices - 1] with
  /// a global or final stage; the target without one.
  Index global_stage_from = 0;
  /// Eigenvalues of the global or final stage (0: none): FastOptions::global_k, or
  /// target / 20 within [k, 100] (2k on one partition; the larger of the two on a strong
  /// reduction's one partition); at most target / 3 and at
  /// least 1.
  int global_k = 0;
  /// The fast engine on a strong reduction of a one-component input above
  /// FastOptions::one_partition_vertices (automatic partitions): the partition levels
  /// stop at this many vertices (one_partition_vertices), then a level of one partition
  /// over the whole mesh (PlannedLevel::whole: k, the one-partition key) takes it to
  /// global_stage_from (3 x target, at least min(20,000, whole_mesh_from / 2)), and the
  /// final stage of a one-partition mesh finishes. 0: none.
  Index whole_mesh_from = 0;
  /// FastOptions::step_weight resolved for the partition levels (0 without the fast
  /// engine); PlannedLevel::step_weight has every level's (the whole-mesh level and the
  /// final stage after it: the one-partition value).
  double step_weight = 0.0;
  /// FastOptions::geometric_weight resolved for the partition levels, as step_weight.
  double geometric_weight = 0.0;
  int threads = 0;  ///< worker threads (SimplifyOptions::threads, 0 resolved to all cores)
  /// PolishOptions::steps resolved (0: no polish; a hierarchy polishes none).
  int polish_steps = 0;
};

struct SimplifyResult {
  Mesh mesh;                      ///< the simplified mesh
  Eigen::SparseMatrix<double> P;  ///< #output by #input projection (rows sum to 1)
  Index input_vertices = 0;
  Index target_vertices = 0;
  int k = 0;                      ///< eigenvalues preserved per partition (the k used)
  int global_k = 0;               ///< eigenvalues of the global stage (0: none ran)
  bool reached_target = false;
  std::string message;            ///< why the target was not reached, if it was not
  /// Output index of each SimplifyOptions::keep entry, in the order given (row kept[i]
  /// of P is e_keep[i]; the vertex is at its input position).
  std::vector<Index> kept;
  std::vector<LevelReport> levels;
  long eigensolves = 0;
  double seconds_partition = 0;   ///< METIS + colouring
  double seconds_simplify = 0;    ///< greedy collapses
  /// Fast and Exact on an input of several parts: output vertices that lay nearer
  /// another part of the input than their own (parts that touch or interpenetrate), moved
  /// to their closest point on their own, so that the closest-point map keeps each
  /// vertex on its part.
  Index moved_to_own_part = 0;
  int polish_steps = 0;           ///< steps of the spectral polish taken (PolishOptions)
  double seconds_polish = 0;      ///< the polish (and its input eigensolve unless computed meanwhile)
  double seconds_total = 0;
  SimplifyPlan plan;              ///< the plan the run followed (plan_simplify())
};

/// The global stage's default k: one eigenvalue per this many target vertices...
inline constexpr Index kGlobalVerticesPerEigenvalue = 20;
/// ...and at most this many.
inline constexpr int kGlobalMaxK = 100;

/// Resolves target_vertices/ratio against an input size; throws ParameterError when
/// the target is not in [1, input_vertices).
Index resolve_target(Index input_vertices, const SimplifyOptions& options);

/// Checks `input` and `options` and resolves them into what simplify() runs: the
/// method's defaults, the target, the partitions, the levels and the global stage. Pure:
/// no partitioning, no eigensolve. Throws InputError for non-manifold or unoriented
/// input and ParameterError for options out of range, as simplify() does.
SimplifyPlan plan_simplify(const Mesh& input, const SimplifyOptions& options = {});

/// Simplifies `input` to the target with `options.method`: the fast engine, the
/// thesis's method (Algorithms 1 and 2 with hierarchical partitioning, similar
/// collapses and batched threads) or one of the baselines.
/// Throws InputError for non-manifold or unoriented input and ParameterError for
/// options out of range.
SimplifyResult simplify(const Mesh& input, const SimplifyOptions& options = {});

/// One level of a hierarchy (simplify_hierarchy()).
struct HierarchyLevel {
  Index target = 0;                    ///< vertices asked for
  Mesh mesh;                           ///< the level: `target` vertices when reached
  Eigen::SparseMatrix<double> P;       ///< #level by #input (rows sum to 1)
  /// #level by #(the level before): the input for the first level (then equal to P),
  /// so that P of level i is P_step of level i times P of level i - 1.
  Eigen::SparseMatrix<double> P_step;
  bool reached_target = false;
  /// The level's vertex of each SimplifyOptions::keep entry, in their order.
  std::vector<Index> kept;
};

struct HierarchyResult {
  /// Finest first; the last is the run's output (run.mesh, run.P).
  std::vector<HierarchyLevel> levels;
  /// The run to the coarsest level: its plan, levels of partitions, times; mesh and P
  /// are the coarsest level's. With a baseline (Qem, Lowpass, Uniform), which runs
  /// once per level from the level before, the times and eigensolves add up and
  /// `levels` is empty.
  SimplifyResult run;
};

/// Simplifies `input` to every count of `level_vertices` in one run: the plan is
/// simplify()'s to the smallest count, and the run stops at each larger one on the way
/// down (every partition's budget aims at it) to take a snapshot, then goes on with the
/// same pieces, reference spectra and tracked eigenpairs. The baselines instead run
/// once per level from the level before. Counts in any order, each in
/// [1, #vertices); `options.target_vertices` and `options.ratio` must be unset (the
/// coarsest level is the target). Throws what simplify() throws, and ParameterError
/// for a count given twice or out of range.
HierarchyResult simplify_hierarchy(const Mesh& input, const std::vector<Index>& level_vertices,
                                   const SimplifyOptions& options = {});

}  // namespace specsimp
