// SPDX-License-Identifier: GPL-3.0-or-later
// The fast engine on one piece (thesis chapter 5's two future-work items).
//
// The piece's first k eigenpairs (Lambda, Phi) are computed exactly once, then
// carried through the collapses: a collapse (u <- v, alpha) restricts the basis with
// its Q (row u' = (1-alpha) Phi_u + alpha Phi_v) and changes L and M only on the
// faces around u and v. In the M-orthonormal Ritz basis the new projected matrices
// are diag(Lambda) + dA and I + dB with dA, dB sums over the star's edges (cotangent
// weights) and vertices (masses), so
//  - screening a trial collapse uses the first-order estimate
//      lambda_i' ~ lambda_i + dA_ii - lambda_i dB_ii     (O(k) per star edge)
//    plus a one-vertex Schur step at the merged vertex,
//  - a candidate reaching the top of the queue is corrected over the hat functions
//    of the merged vertex and its ring (a Schur-complement step per eigenvalue),
//  - committing one solves a k x k Rayleigh-Ritz problem on Q Phi plus one local
//    correction per eigenvector (by first-order perturbation when its rotations are
//    small) and rotates Phi,
//  - an exact eigensolve refreshes (Lambda, Phi) every `refresh_fraction` collapses.
// Candidates live in a priority queue keyed by the marginal L_evd increase; an entry
// is re-keyed when popped (lazy update) and edges around a collapse are re-estimated.
// Threads of the pass with no piece left join this one's team (spin_team.h): they
// share the re-estimates and correct the queue's next entry ahead, with the same
// results as one thread.
//
// This file runs one piece (candidate selection, commits, refreshes); its parts:
// star.h (a trial collapse's neighbourhood), ritz_basis.h (the tracked eigenbasis),
// estimator.h (first order, Schur correction, the commit's Rayleigh-Ritz problem),
// marginal_cost.h (the queue's key) and candidates.h (the queue).
#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/operators.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>

#include "../piece_work.h"
#include "../quadrics.h"
#include "candidates.h"
#include "estimator.h"
#include "fast_piece.h"
#include "marginal_cost.h"
#include "ritz_basis.h"
#include "spin_team.h"
#include "star.h"

namespace specsimp::detail {
namespace {

/// Edges estimated per parallel task when every candidate is rebuilt.
constexpr size_t kRebuildGrain = 32;
/// A popped entry is still the cheapest unless its fresh key exceeds the next one's by
/// more than this relative round-off (which would make equal keys trade places forever).
constexpr double kKeyTolerance = 1e-15;

/// Sorts [first, last) ascending, as std::sort would (the same values in the same
/// order), in O(n + inversions): an estimate's eigenvalues move little from the sorted
/// lambda, so insertion is cheaper than introsort's partitions. With a NaN, whose
/// order std::sort leaves unspecified, std::sort itself.
void sort_estimate(double* first, double* last) {
  bool nan = false;  // without an early exit, so that the loop vectorises
  for (const double* p = first; p != last; ++p) nan |= *p != *p;
  if (nan) {
    std::sort(first, last);
    return;
  }
  for (double* p = first + (first != last); p < last; ++p) {
    const double x = *p;
    double* q = p;
    for (; q != first && x < q[-1]; --q) *q = q[-1];
    *q = x;
  }
}

class FastPiece {
 public:
  FastPiece(EditMesh& mesh, ProjectionTracker& tracker, const std::vector<int>& labels,
            const SimplifyOptions& options, PieceWork& work, FastPieceState& state,
            const FastRun& how)
      : mesh_(mesh),
        tracker_(tracker),
        options_(options),
        work_(work),
        state_(state),
        how_(how),
        view_{mesh, labels, work},
        estimator_(mesh, view_, basis_),
        cost_(options.cost, work.lambda_in, basis_.lambda(), options.fast.cost_head.value_or(0),
              options.fast.step_weight.value_or(0.0)),
        optimal_(work.small_part && options.fast.part_optimum) {
    cheap_legality_ = options.legality;
    cheap_legality_.check_input_surface = false;
  }

  ~FastPiece() {
    if (!team_) return;
    how_.board->withdraw(team_.get());
    team_->close();
  }
  FastPiece(const FastPiece&) = delete;
  FastPiece& operator=(const FastPiece&) = delete;

  /// True when it yielded at a refresh (FastRun::yield_at_refresh).
  bool run() {
    if (how_.board && how_.team_capacity > 0) {
      team_ = std::make_shared<SpinTeam>(how_.team_capacity);
      team_scratch_.resize(static_cast<size_t>(team_->size()));
      how_.board->post(team_);
      basis_.set_parallel([this](size_t n, const std::function<void(size_t)>& body) {
        if (n > 1 && team_->helpers() > 0)
          team_->run(n, [&](size_t i, int) { body(i); });
        else
          serial_for(n, body);
      });
    }
    mark_interior();
    refresh();
    if (!work_.has_reference) {
      work_.lambda_in = basis_.lambda();
      state_.area_in = area_;
      work_.has_reference = true;
      cost_.update(true, scale());
    }
    if (basis_.k() == 0) {
      work_.exhausted = true;
      return false;
    }
    star_stamp_.assign(work_.vertices.size(), 0u);
    rebuild_candidates();
    while (work_.done < work_.budget && work_.alive > work_.floor && !work_.stopped()) {
      Index u = -1, v = -1;
      double alpha = 0.5;
      if (!select(u, v, alpha)) {
        // Lazily handled edges that were refused may have become legal since.
        if (!lazy_since_rebuild_) {
          work_.exhausted = true;
          return false;
        }
        rebuild_candidates();
        continue;
      }
      commit(u, v, alpha);
      if (options_.fast.rescore_every > 0 && ++since_rescore_ >= options_.fast.rescore_every) {
        since_rescore_ = 0;
        rebuild_candidates();
      }
      if (work_.alive <= refresh_at_ && work_.done < work_.budget && work_.alive > work_.floor) {
        if (how_.yield_at_refresh) return true;  // run() starts with the same refresh
        refresh();
        if (basis_.k() == 0) {
          work_.exhausted = true;
          return false;
        }
        // Re-estimate everything in the fresh basis (keeping the old shifts and only
        // re-keying is cheaper but measured worse).
        rebuild_candidates();
      }
    }
    return false;
  }

 private:
  bool inside(Index v) const { return view_.inside(v); }
  int slot(Index v) const { return view_.slot(v); }
  /// May (a, b) be collapsed here: both inside and, in an interior-only pass, both
  /// away from the piece's border (all their neighbours inside).
  bool eligible(Index a, Index b) const {
    return inside(a) && inside(b) &&
           (!how_.interior_only || (interior_[slot(a)] && interior_[slot(b)]));
  }

  /// Interior-only passes: marks the vertices whose neighbours all lie inside. A
  /// collapse of two such vertices keeps the merged one interior and touches nothing
  /// outside, so pieces in such a pass can run side by side, adjacent or not.
  void mark_interior() {
    if (!how_.interior_only) return;
    interior_.assign(work_.vertices.size(), 0);
    for (size_t i = 0; i < work_.vertices.size(); ++i) {
      const Index v = work_.vertices[i];
      interior_[i] = mesh_.vertex_alive(v) && interior_vertex(mesh_, view_.labels, v);
    }
  }

  /// Changes of v's star an estimate of one of its edges stands before it is estimated
  /// again: none at an ordinary vertex; an eighth of its faces at a high-valence one.
  /// Every collapse beside such a vertex takes a face or two from its star, and
  /// re-estimating all its edges after each of them costs O(valence) estimates per
  /// collapse.
  unsigned star_slack(Index v) const {
    return high_valence(mesh_, v) ? static_cast<unsigned>(mesh_.star(v).size() / 8) : 0u;
  }

  /// The star of an end changed more than the candidate's estimate stands (commit()
  /// bumps the stamps); the unsigned differences count the changes across a wrap.
  bool stale(const Candidate& c) const {
    return star_stamp_[slot(c.u)] - c.stamp[0] > c.slack[0] ||
           star_stamp_[slot(c.v)] - c.stamp[1] > c.slack[1];
  }

  /// mesh_.neighbors(v, out), in the same order, in O(valence) rather than its
  /// O(valence^2) at a high-valence vertex.
  void neighbors(Index v, std::vector<Index>& out) {
    if (!high_valence(mesh_, v)) {
      mesh_.neighbors(v, out);
      return;
    }
    out.clear();
    if (seen_.size() < static_cast<size_t>(mesh_.vertex_capacity()))
      seen_.assign(static_cast<size_t>(mesh_.vertex_capacity()), 0);
    for (Index f : mesh_.star(v)) {
      if (!mesh_.face_alive(f)) continue;
      for (Index w : mesh_.face(f))
        if (w != v && !seen_[w]) {
          seen_[w] = 1;
          out.push_back(w);
        }
    }
    for (Index w : out) seen_[w] = 0;
  }

  /// Exact eigenpairs of the current piece operator; Phi rows by slot.
  void refresh() {
    std::vector<int> local;
    const Mesh sub = piece_submesh(mesh_, work_, local);
    const int n = sub.num_vertices();
    basis_.clear(static_cast<Eigen::Index>(work_.vertices.size()));
    refresh_at_ =
        static_cast<Index>(std::floor((1.0 - options_.fast.refresh_fraction) * work_.alive));
    if (n < 3) return;
    const int k = std::min(work_.k > 0 ? work_.k : options_.k.value_or(0), n - 1);
    EigenSolverOptions eo;
    eo.stop = work_.stop;  // a cancelled run does not wait for a large piece's solve
    const Eigen::VectorXd mass = barycentric_mass(sub);
    area_ = mass.sum();  // exact again (commits add their estimated changes)
    const EigenPairs e = generalized_eigs(cotan_laplacian(sub), mass, k, eo);
    ++work_.eigensolves;
    basis_.reset(e.values, e.vectors, local);
    if (work_.has_reference && work_.lambda_in.size() > k) work_.lambda_in.conservativeResize(k);
    cost_.update(work_.has_reference, scale());
  }

  /// The scale the key compares spectra at (FastOptions::scale_invariant): the
  /// piece's area over its area at the reference, after a change of `change`.
  double scale(double change = 0.0) const {
    if (!options_.fast.scale_invariant || !(state_.area_in > 0)) return 1.0;
    const double s = (area_ + change) / state_.area_in;
    return s > 0 && std::isfinite(s) ? s : 1.0;
  }

  /// The change of the piece's area by the trial collapse in sc (collapsed_star()
  /// after prepare_star()): its star's masses after minus before.
  static double area_change(const Scratch& sc) {
    double change = 0.0;
    for (size_t i = 0; i < sc.mass0.size(); ++i) change += sc.mass1[i] - sc.mass0[i];
    return change;
  }

  /// Legality and estimated eigenvalue shifts of every placement of edge (u < v);
  /// with_correction false: first order only (screening). An edge whose v is locked is
  /// estimated as (v, u): the locked end survives, at placement 0 only. Reads the mesh
  /// only, so candidates can be estimated in parallel.
  void estimate_candidate(Index u, Index v, Candidate& c, Scratch& sc, bool with_correction) const {
    sc.topo_valid = false;  // the mesh may have changed since the last candidate
    sc.at = nullptr;
    if (mesh_.locked(v)) std::swap(u, v);
    c.u = u;
    c.v = v;
    const Eigen::Index k = basis_.k();
    const auto& alphas = options_.fast.placements;
    const size_t n_all = alphas.size() + (optimal_ ? 1 : 0);  // the last: at_of()
    const Eigen::Index np = static_cast<Eigen::Index>(n_all);
    c.delta.resize(k, np);
    c.legal.assign(n_all, 0);
    c.geo.assign(n_all, 0.0);
    c.area.assign(n_all, 0.0);
    c.valid = false;
    c.stamp = {{star_stamp_[slot(u)], star_stamp_[slot(v)]}};
    c.slack = {{star_slack(u), star_slack(v)}};
    c.corrected = with_correction || !options_.fast.local_correction;
    // A screening estimate skips the legality checks (a good part of its cost): the
    // candidate is checked when it reaches the top of the queue and is corrected.
    // The cheap rules here; the input-surface rule (closest-point queries) only for the
    // placement about to be committed (select()).
    const bool check = c.corrected;
    sc.placements.resize(n_all);
    if (check && mesh_.check_topology(u, v, cheap_legality_) != CollapseCheck::Legal) return;
    // At a high-valence end: only the placement leaving it in place, if there is one
    // (its estimate costs O(the other end's valence), StarEstimator::changed_end()).
    Index only = -1;
    for (double a : alphas)
      if (only < 0) only = estimator_.changed_end(u, v, a);
    // A small part's last placement: the quadric's minimum, off the edge (its rows
    // interpolate at the point's projection onto the edge), where no end is locked and
    // both have ordinary valences. On the edge a part of few vertices shrinks into an
    // inscribed polyhedron; there its own eigenvalues lie above the mesh's low spectrum,
    // and its area and the closest-point map to it are what the mesh's spectrum and
    // functional map see (bench/results/heldout-components.md).
    bool opt = false;
    if (optimal_ && how_.quadrics && only < 0 && !mesh_.locked(u) && !mesh_.locked(v) &&
        !high_valence_edge(mesh_, u, v)) {
      const Eigen::Vector3d& pu = mesh_.position(u);
      const Eigen::Vector3d& pv = mesh_.position(v);
      if (how_.quadrics->optimum(u, v, pu, pv, c.opt_pos)) {
        const Eigen::Vector3d e = pv - pu;
        c.opt_alpha = std::clamp(e.dot(c.opt_pos - pu) / e.squaredNorm(), 0.0, 1.0);
        opt = std::isfinite(c.opt_alpha);
      }
    }
    for (size_t j = 0; j < n_all; ++j) {
      const Eigen::Vector3d* at = at_of(c, j);
      if (at && !opt) continue;
      const double a = alpha_of(c, j);
      if (!mesh_.locks_allow(u, v, a)) continue;  // screening checks nothing else
      if (!at && only >= 0 && estimator_.changed_end(u, v, a) != only) continue;
      const Eigen::Vector3d p = at ? *at : mesh_.merged_position(u, v, a);
      if (check && mesh_.check_placement_at(u, v, a, p, cheap_legality_) != CollapseCheck::Legal)
        continue;
      if (!c.valid) estimator_.prepare_star(u, v, sc, true, only);
      sc.at = at;
      estimator_.first_order(u, v, a, sc, sc.placements[j]);
      sc.at = nullptr;
      c.area[j] = area_change(sc);
      if (how_.quadrics) c.geo[j] = how_.quadrics->key_term(u, v, p);
      c.legal[j] = 1;
      c.valid = true;
    }
    if (!c.valid) return;
    const bool correction =
        options_.fast.local_correction && with_correction && !high_valence_edge(mesh_, u, v);
    if (!correction) {
      for (Eigen::Index j = 0; j < np; ++j)
        if (c.legal[j]) set_shifts(c.delta.col(j), sc.placements[j].screen);
      return;
    }
    // Correct only the placements whose screened cost is near the best one: the others
    // are set aside until the edge is estimated again.
    const double margin = options_.fast.placement_margin;
    if (margin >= 0 && np > 1) {
      double best = std::numeric_limits<double>::infinity();
      sc.placement_cost.assign(n_all, best);
      for (Eigen::Index j = 0; j < np; ++j)
        if (c.legal[j]) {
          sc.sorted = sc.placements[j].screen;
          sort_estimate(sc.sorted.data(), sc.sorted.data() + sc.sorted.size());
          best = std::min(best, sc.placement_cost[j] =
                                    cost_.of_estimate(sc.sorted, scale(c.area[j])) + c.geo[j]);
        }
      for (Eigen::Index j = 0; j < np; ++j)
        if (c.legal[j] && sc.placement_cost[j] - best > margin * std::abs(best)) c.legal[j] = 0;
    }
    for (Eigen::Index j = 0; j < np; ++j)
      if (c.legal[j]) {
        const size_t jj = static_cast<size_t>(j);
        sc.at = at_of(c, jj);
        estimator_.correct(u, v, alpha_of(c, jj), sc.placements[j], sc);
        sc.at = nullptr;
        set_shifts(c.delta.col(j), sc.placements[j].est);
      }
  }

  /// Placement j of candidate c: its alpha, and where the merged vertex goes (null: on
  /// the edge at alpha).
  double alpha_of(const Candidate& c, size_t j) const {
    return j < options_.fast.placements.size() ? options_.fast.placements[j] : c.opt_alpha;
  }
  const Eigen::Vector3d* at_of(const Candidate& c, size_t j) const {
    return j < options_.fast.placements.size() ? nullptr : &c.opt_pos;
  }

  /// shifts = sorted(estimate) - lambda, without temporaries.
  void set_shifts(Eigen::Ref<Eigen::VectorXd> shifts, const Eigen::VectorXd& estimate) const {
    shifts = estimate;
    sort_estimate(shifts.data(), shifts.data() + shifts.size());
    shifts -= basis_.lambda();
  }

  /// (Re)computes the eigenvalue shifts of every legal placement of edge (u, v).
  void score_edge(Index u, Index v) {
    if (u > v) std::swap(u, v);
    const int index = queue_.find_or_add(u, v);
    Candidate& c = queue_.at(index);
    const unsigned version = c.version + 1;
    estimate_candidate(u, v, c, scratch_, !options_.fast.screening);
    c.version = version;
    if (c.valid) push(index);
  }

  /// Estimates every edge of the piece, in parallel (the estimates only read the
  /// mesh; each thread has its own Scratch), then fills the heap in edge order.
  void rebuild_candidates() {
    spec_index_ = -1;
    lazy_since_rebuild_ = false;
    queue_.clear();
    std::vector<std::pair<Index, Index>> edges;
    for (Index u : work_.vertices) {
      if (!mesh_.vertex_alive(u)) continue;
      for (Index w : mesh_.neighbors(u))
        if (w > u && eligible(u, w)) edges.emplace_back(u, w);
    }
    estimate_edges(edges, queue_.all());
    for (size_t i = 0; i < edges.size(); ++i) {
      queue_.name(edges[i].first, edges[i].second, static_cast<int>(i));
      push_keyed(static_cast<int>(i), keys_[i]);
    }
  }

  /// Best placement of a candidate against the current spectrum: the marginal cost
  /// L_evd(Lambda_in, Lambda + delta) - L_evd(Lambda_in, Lambda), O(k) per placement.
  double key_of(const Candidate& c, int& best_j) const {
    double best = std::numeric_limits<double>::infinity();
    best_j = -1;
    for (size_t j = 0; j < c.legal.size(); ++j) {
      if (!c.legal[j]) continue;
      double cost =
          cost_.of_shifts(c.delta.col(static_cast<Eigen::Index>(j)).data(), scale(c.area[j])) +
          c.geo[j];
      if (options_.fast.key_seed != 0) cost += kKeyJitter * std::abs(cost) * jitter(c.u, c.v, j);
      if (cost < best) {
        best = cost;
        best_j = static_cast<int>(j);
      }
    }
    return best;
  }

  /// FastOptions::key_seed's factor of edge (u, v)'s placement j: in [-1, 1), a hash
  /// (splitmix64's finaliser) of the edge, the placement and the seed.
  double jitter(Index u, Index v, size_t j) const {
    uint64_t x = (static_cast<uint64_t>(std::min(u, v)) << 32) ^
                 static_cast<uint64_t>(std::max(u, v));
    x ^= (static_cast<uint64_t>(options_.fast.key_seed) + 1) * 0x9E3779B97F4A7C15ull +
         j * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    x ^= x >> 31;
    return static_cast<double>(x >> 11) * 0x1.0p-52 - 1.0;
  }

  /// A candidate's key and best placement (key_of(); placement -1: none legal).
  struct Keyed {
    double key = 0.0;
    int placement = -1;
  };
  Keyed keyed(const Candidate& c) const {
    Keyed k;
    if (c.valid) k.key = key_of(c, k.placement);
    return k;
  }

  void push(int index) { push_keyed(index, keyed(queue_.at(index))); }
  /// Queues candidate `index` at its key computed beforehand (keyed(), with the same
  /// spectrum: the parallel estimates key their candidates too); none when no placement
  /// is legal.
  void push_keyed(int index, const Keyed& k) {
    const Candidate& c = queue_.at(index);
    if (k.placement >= 0) queue_.push({k.key, c.u, c.v, index, c.version});
  }

  /// Lazy greedy (thesis chapter 5, first item): the stored eigenvalue shifts are
  /// local, but their L_evd weighting moves with the piece's spectrum, so a popped
  /// entry is re-keyed against the current spectrum and pushed back when it is no
  /// longer the cheapest. Shifts are re-estimated only around each collapse.
  bool select(Index& u, Index& v, double& alpha) {
    while (!queue_.empty()) {
      const HeapEntry top = queue_.top();
      queue_.pop();
      Candidate& c = queue_.at(top.index);
      if (!c.valid || c.version != top.version) continue;  // superseded
      if (stale(c)) {                                      // a high-valence edge whose star changed
        estimate_candidate(c.u, c.v, c, scratch_, !options_.fast.screening);
        ++c.version;
        if (c.valid) push(top.index);
        continue;
      }
      if (!c.corrected) {  // screened by first order: correct it now, queue again
        correct_top(top.index);
        ++c.version;
        if (c.valid) push(top.index);
        continue;
      }
      int j = -1;
      const double key = key_of(c, j);
      if (j < 0) continue;
      if (!queue_.empty() && key > queue_.top().key + kKeyTolerance * (1.0 + std::abs(key))) {
        queue_.push({key, c.u, c.v, top.index, c.version});
        continue;
      }
      const size_t jj = static_cast<size_t>(j);
      const Eigen::Vector3d* at = at_of(c, jj);
      const double a = alpha_of(c, jj);
      if (mesh_.vertex_alive(c.u) && mesh_.vertex_alive(c.v) &&
          mesh_.check_collapse_at(c.u, c.v, a, at ? *at : mesh_.merged_position(c.u, c.v, a),
                                  options_.legality) == CollapseCheck::Legal) {
        u = c.u;
        v = c.v;
        alpha = a;
        commit_at_ = at ? std::optional<Eigen::Vector3d>(*at) : std::nullopt;
        c.valid = false;
        return true;
      }
      c.legal[j] = 0;  // illegal now: changed since scored, or the input-surface rule
      c.valid = std::find(c.legal.begin(), c.legal.end(), 1) != c.legal.end();
      if (c.valid) push(top.index);
    }
    return false;
  }

  /// Corrects the screened candidate `index`, just popped from the top of the queue.
  /// With a team, the next entry of the queue is corrected at the same time when it is
  /// current and screened too: it often comes up next, in this select() (which
  /// changes no mesh), and then takes that result. A result not taken is dropped; the
  /// estimates are the same as one at a time. (rescore() corrects one ahead too.)
  void correct_top(int index) {
    Candidate& c = queue_.at(index);
    if (spec_index_ == index && spec_version_ == c.version) {
      spec_.version = c.version;
      std::swap(c, spec_);
      spec_index_ = -1;
      return;
    }
    // Ahead only with a helper to do it: alone, the owner would correct both.
    const bool helped = team_ && team_->helpers() > 0;
    const int next = helped ? speculation_target(index) : -1;
    if (next < 0) {
      estimate_candidate(c.u, c.v, c, scratch_, true);
      return;
    }
    const Candidate& n = queue_.at(next);
    spec_index_ = next;
    spec_version_ = n.version;
    const Index nu = n.u, nv = n.v;
    basis_.set_concurrent(true);
    team_->run(2, [&](size_t i, int member) {
      Scratch& sc = team_scratch_[static_cast<size_t>(member)];
      if (i == 0)
        estimate_candidate(c.u, c.v, c, sc, true);
      else
        estimate_candidate(nu, nv, spec_, sc, true);
    });
    basis_.set_concurrent(false);
  }

  /// The candidate of the queue's top entry, when that entry is current and its
  /// candidate (not `index`) awaits its correction; -1 otherwise. The entries above it
  /// that select() would drop (superseded, or of an invalid candidate) are dropped
  /// first: the queue pops the rest in the same order.
  int speculation_target(int index) {
    while (!queue_.empty()) {
      const HeapEntry& top = queue_.top();
      const Candidate& n = queue_.at(top.index);
      if (top.index == index || (n.valid && n.version == top.version)) break;
      queue_.pop();
    }
    if (queue_.empty()) return -1;
    const HeapEntry& top = queue_.top();
    const Candidate& n = queue_.at(top.index);
    if (top.index == index || !n.valid || n.version != top.version || n.corrected || stale(n))
      return -1;
    return top.index;
  }

  /// Collapses, updates the Ritz basis exactly (k x k Rayleigh-Ritz, enriched by the
  /// local correction: StarEstimator::commit_system) and re-queues the edges whose cost
  /// changed.
  void commit(Index u, Index v, double alpha) {
    spec_index_ = -1;  // a correction made ahead holds until the mesh changes
    Scratch& sc = scratch_;
    Eigen::MatrixXd Af, Bf, W;
    const std::optional<Eigen::Vector3d> at = commit_at_;
    commit_at_.reset();
    sc.at = at ? &*at : nullptr;
    estimator_.commit_system(u, v, alpha, options_.fast.local_correction, sc, Af, Bf, W);
    sc.at = nullptr;
    area_ += area_change(sc);
    neighbors(v, rec_neighbors_v_);
    basis_.merge_rows(slot(u), slot(v), alpha);
    const CollapseRecord rec =
        at ? mesh_.collapse_at(u, v, alpha, *at) : mesh_.collapse(u, v, alpha);
    tracker_.apply(rec);
    if (how_.quadrics) how_.quadrics->merge(u, v);
    work_.count_collapse();
    Eigen::VectorXd lambda_rr;
    Eigen::MatrixXd Yc;
    if (basis_.solve_rayleigh_ritz(Af, Bf, lambda_rr, Yc)) {
      hat_slots_.clear();
      for (Eigen::Index i = 0; i < W.rows(); ++i) hat_slots_.push_back(slot(sc.local.S[i]));
      basis_.rotate(lambda_rr, Yc, W, hat_slots_);
      cost_.update(work_.has_reference, scale());
    } else {
      refresh_at_ = work_.alive + 1;  // basis broke down: refresh right away
    }
    // Drop the edges of v; re-score the edges around the merged vertex and its ring
    // (their faces changed).
    for (Index w : rec_neighbors_v_) {
      const int index = queue_.find(v, w);
      if (index >= 0) {
        queue_.at(index).valid = false;
        ++queue_.at(index).version;
      }
    }
    // Re-estimate the edges around the merged vertex and its ring (their faces
    // changed); a lazier variant (mark them, re-estimate on pop) measured worse. It
    // serves the edges at high-valence vertices (kHighValence): their stamps change.
    std::vector<Index>& ring = ring_;
    neighbors(u, ring);
    ring.push_back(u);
    ++star_stamp_[slot(v)];
    std::vector<std::pair<Index, Index>>& edges = edges_;
    edges.clear();
    for (Index a : ring) {
      if (!inside(a)) continue;
      ++star_stamp_[slot(a)];
      if (!high_valence(mesh_, a)) {
        mesh_.neighbors(a, around_);
        for (Index b : around_)
          if (eligible(a, b) && !high_valence(mesh_, b))
            edges.emplace_back(std::min(a, b), std::max(a, b));
        continue;
      }
      lazy_since_rebuild_ = true;
      // Only u gains edges, those to v's neighbours: they have no candidate yet.
      if (a == u)
        for (Index b : rec_neighbors_v_)
          if (b != u && eligible(u, b) && queue_.find(u, b) < 0)
            edges.emplace_back(std::min(u, b), std::max(u, b));
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    rescore(edges);
  }

  /// Estimates edges (u < v) into out[i] and their keys into keys_[i], on the team when
  /// this piece has one (a Scratch per member), else in order on this thread; in edge
  /// order either way (deterministic).
  void estimate_edges(const std::vector<std::pair<Index, Index>>& edges,
                      std::vector<Candidate>& out) {
    out.resize(edges.size());
    keys_.resize(edges.size());
    basis_.set_concurrent(true);
    const bool with_correction = !options_.fast.screening;
    const auto estimate = [&](size_t i, Scratch& sc) {
      estimate_candidate(edges[i].first, edges[i].second, out[i], sc, with_correction);
      keys_[i] = keyed(out[i]);
    };
    if (team_) {
      const size_t chunks = (edges.size() + kRebuildGrain - 1) / kRebuildGrain;
      team_->run(chunks, [&](size_t chunk, int member) {
        Scratch& sc = team_scratch_[static_cast<size_t>(member)];
        const size_t end = std::min(edges.size(), (chunk + 1) * kRebuildGrain);
        for (size_t i = chunk * kRebuildGrain; i < end; ++i) estimate(i, sc);
      });
    } else {
      for (size_t i = 0; i < edges.size(); ++i) estimate(i, scratch_);
    }
    basis_.set_concurrent(false);
  }

  /// Re-estimates and keys the edges (u < v) around a commit: on the team when a
  /// helper serves it, serially otherwise. (A commit's few dozen edges are too short a
  /// loop for a task pool whose workers sleep between commits; the team's helpers
  /// spin.) On the team, the queue's top is corrected
  /// meanwhile when it awaits its correction (it is none of these edges: their stars
  /// changed), as correct_top() would in the next select() if it stays on top.
  /// Queued in edge order either way: the output does not depend on the threads.
  void rescore(const std::vector<std::pair<Index, Index>>& edges) {
    if (!team_ || team_->helpers() == 0 || !options_.fast.screening || edges.size() < 2) {
      for (const auto& [a, b] : edges) score_edge(a, b);
      return;
    }
    rescored_.clear();
    for (const auto& [a, b] : edges) rescored_.push_back(queue_.find_or_add(a, b));
    keys_.resize(edges.size());
    const int ahead = speculation_target(-1);
    Index au = -1, av = -1;
    if (ahead >= 0) {
      spec_index_ = ahead;
      spec_version_ = queue_.at(ahead).version;
      au = queue_.at(ahead).u;
      av = queue_.at(ahead).v;
    }
    basis_.set_concurrent(true);
    // The correction first: it takes several re-estimates' time.
    const size_t first = ahead >= 0 ? 1 : 0;
    team_->run(edges.size() + first, [&](size_t item, int member) {
      if (item < first) {
        estimate_candidate(au, av, spec_, team_scratch_[static_cast<size_t>(member)], true);
        return;
      }
      const size_t i = item - first;
      Candidate& c = queue_.at(rescored_[i]);
      const unsigned version = c.version + 1;
      estimate_candidate(edges[i].first, edges[i].second, c,
                         team_scratch_[static_cast<size_t>(member)], false);
      c.version = version;
      keys_[i] = keyed(c);
    });
    basis_.set_concurrent(false);
    for (size_t i = 0; i < rescored_.size(); ++i) push_keyed(rescored_[i], keys_[i]);
  }

  EditMesh& mesh_;
  ProjectionTracker& tracker_;
  const SimplifyOptions& options_;
  PieceWork& work_;
  FastPieceState& state_;
  const FastRun& how_;
  PieceView view_;
  RitzBasis basis_;
  StarEstimator estimator_;
  MarginalCost cost_;
  LegalityOptions cheap_legality_;  ///< options_.legality without the input-surface rule
  /// A small part (PieceWork::small_part, FastOptions::part_optimum) also tries the
  /// merged quadric's minimum, off the edge, as a last placement (estimate_candidate()).
  const bool optimal_;
  std::optional<Eigen::Vector3d> commit_at_;  ///< select()'s placement when off the edge
  Scratch scratch_;                 ///< for the serial parts
  std::vector<char> interior_;      ///< per slot, interior-only passes
  Index refresh_at_ = 0;
  double area_ = 0.0;  ///< the piece's area (exact at refreshes, then estimated)
  int since_rescore_ = 0;
  CandidateQueue queue_;
  std::vector<Index> rec_neighbors_v_;
  std::vector<unsigned> star_stamp_;  ///< per slot, bumped when the vertex's star changes
  std::vector<char> seen_;            ///< per kernel vertex, neighbors() at high valence
  bool lazy_since_rebuild_ = false;   ///< some edge was left to its stamp since the rebuild
  // commit()'s buffers (kept between collapses)
  std::vector<Index> ring_, around_;
  std::vector<std::pair<Index, Index>> edges_;
  std::vector<int> hat_slots_;
  std::vector<int> rescored_;  ///< rescore()'s candidate indices
  std::vector<Keyed> keys_;    ///< the parallel estimates' keys (estimate_edges(), rescore())
  /// The threads helping with the estimates (null: none; FastRun::board), and a
  /// Scratch per member.
  std::shared_ptr<SpinTeam> team_;
  std::vector<Scratch> team_scratch_;
  /// correct_top()'s correction made ahead: of candidate spec_index_ (-1: none) at
  /// version spec_version_.
  Candidate spec_;
  int spec_index_ = -1;
  unsigned spec_version_ = 0;
};

}  // namespace

bool run_fast_piece(EditMesh& mesh, ProjectionTracker& tracker, const std::vector<int>& labels,
                    const SimplifyOptions& options, PieceWork& work, FastPieceState& state,
                    const FastRun& how) {
  return FastPiece(mesh, tracker, labels, options, work, state, how).run();
}

}  // namespace specsimp::detail
