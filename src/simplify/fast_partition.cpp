// Fast per-partition engine (issue 5; thesis chapter 5's two future-work items).
//
// The partition's first k eigenpairs (Lambda, Phi) are computed exactly once, then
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
#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>

#include <Eigen/Eigenvalues>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <queue>
#include <unordered_map>
#include <tuple>

#include "partition_work.h"

namespace specsimp::detail {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// A candidate collapse: the estimated eigenvalue shifts of each placement.
struct Candidate {
  Index u = -1, v = -1;
  Eigen::MatrixXd delta;   ///< k x #placements: estimated lambda' - lambda
  std::vector<char> legal;  ///< per placement
  bool valid = false;      ///< some placement is legal and the edge exists
  bool corrected = false;  ///< shifts include the local correction (or it is off)
  unsigned version = 0;    ///< bumped at every re-estimate; older heap entries are stale
  unsigned stamp = 0;      ///< its ends' star stamps (summed) when it was estimated
};

struct HeapEntry {
  double key;
  Index u, v;
  int index;
  unsigned version;
  bool operator>(const HeapEntry& o) const { return std::tie(key, u, v) > std::tie(o.key, o.u, o.v); }
};

/// Cotangent weights w (w[c] for the edge opposite corner c) and a third of the area
/// of a triangle, from one cross product (the three corners share |n| = 2 area).
inline void face_terms(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       Eigen::Vector3d& w, double& third) {
  const Eigen::Vector3d ab = b - a, bc = c - b, ca = a - c;
  const double cross = ab.cross(ca).norm();
  third = cross / 6.0;
  w = {-ab.dot(ca) / cross, -bc.dot(ab) / cross, -ca.dot(bc) / cross};
  // A degenerate face adds nothing, as in cotan_laplacian() (face_cotangents).
  if (!(cross > 0) || !(w.cwiseAbs().maxCoeff() <= kMaxCotangent)) {
    w.setZero();
    return;
  }
  w *= 0.5;
}

using ConstRow = Eigen::Map<const Eigen::ArrayXd>;

/// Sums of the per-face terms of the projected matrices' change: the diagonals
/// (dA_ii, dB_ii) and, for each cluster of repeated eigenvalues, its full block.
struct Accumulator {
  Eigen::ArrayXd dA, dB;
  std::vector<Eigen::MatrixXd> bA, bB;
};

/// First-order estimate of one placement: the eigenvalues (unsorted, one per basis
/// vector), the diagonals a = diag(A'), b = diag(B') of the projected matrices in the
/// basis that diagonalises the perturbation inside each cluster, and those rotations.
struct FirstOrder {
  Eigen::VectorXd est;
  Eigen::VectorXd screen;
  Eigen::ArrayXd a, b;
  std::vector<Eigen::MatrixXd> rotations;  ///< per cluster
};

/// The collapsed operator restricted to a small set S of vertices around the merged
/// vertex (the merged vertex and its ring): L'_SS, M'_SS, and (L' X)_S, X_S for the
/// restricted basis X = Q Phi. Used for the local enrichment of the basis by the hat
/// functions of S.
struct LocalSystem {
  std::vector<Index> S;       ///< kernel ids (the merged vertex is u)
  RowMatrix X;                ///< |S| x k rows of Q Phi
  RowMatrix LX;               ///< |S| x k rows of L' Q Phi
  Eigen::MatrixXd D;          ///< |S| x |S| block of L'
  Eigen::VectorXd m;          ///< |S| lumped masses in M'
};

/// A face of the collapsed neighbourhood: vertices (v renamed u) and their index in S.
struct LocalTriangle {
  std::array<Index, 3> t;
  std::array<int, 3> in;
};

/// Small integers keyed by partition slot, emptied in O(1) (a stamp per use): the
/// local ids of a star's vertices without a linear search, which a vertex of valence
/// n would make O(n^2) per estimate.
class SlotMap {
 public:
  /// Empties the map and makes room for `slots` keys.
  void clear(size_t slots) {
    if (stamp_.size() < slots) {
      stamp_.resize(slots, 0);
      value_.resize(slots);
    }
    if (++epoch_ == 0) {  // wrapped: forget every old stamp
      std::fill(stamp_.begin(), stamp_.end(), 0u);
      epoch_ = 1;
    }
  }
  /// The value at `slot`, or -1 when it has none.
  int find(int slot) const { return stamp_[slot] == epoch_ ? value_[slot] : -1; }
  void set(int slot, int value) {
    stamp_[slot] = epoch_;
    value_[slot] = value;
  }

 private:
  std::vector<unsigned> stamp_;
  std::vector<int> value_;
  unsigned epoch_ = 0;
};

/// Per-thread work space of the estimators.
struct Scratch {
  /// Cached topology of the last (u, v) (valid until the mesh changes).
  Index topo_u = -1, topo_v = -1;
  bool topo_valid = false;
  std::vector<Index> faces, local_faces;
  std::vector<LocalTriangle> tris;  ///< the triangles at the merged vertex
  LocalSystem base;   ///< the alpha-independent part of the local system of (topo_u, topo_v)
  LocalSystem local;
  Eigen::RowVectorXd diff;
  // The star of (u, v) as weighted edges and vertices (prepare_star, collapsed_star).
  struct StarFace {
    std::array<Index, 3> t;
    std::array<int, 3> id;  ///< local vertex ids (0 = u, 1 = v, then the ring)
    bool removed;           ///< contains both u and v
    int merged_corner;      ///< the corner at u or v (kept faces)
    int rim;                ///< the edge opposite it (kept faces), index into rim
  };
  std::vector<StarFace> star;
  bool partial = false;  ///< only the faces a placement changes (FastPartition::changed_end)
  std::vector<Index> verts;                ///< by local id
  std::vector<const double*> rows;         ///< Ritz rows by local id (into the ritz() cache)
  std::vector<std::pair<int, int>> rim;    ///< edges of the kept faces away from u and v
  SlotMap star_id;                         ///< local id of a star vertex, by slot
  std::vector<int> rim_head, rim_next;     ///< rim edges by their lower local id (lists)
  SlotMap in_S;                            ///< index in the local system's S, by slot
  // Before the collapse: weights of the edges (u, c) (c = 1: the edge (u, v)) and (v, c),
  // of the rim edges, and lumped masses, by local id.
  std::vector<double> spoke_u0, spoke_v0, rim_w0, mass0;
  // After it (per placement): weights of (merged, c), of the rim edges, masses; the
  // merged vertex's mass in mass1[0].
  std::vector<double> spoke1, rim_w1, mass1;
  // Diagonal terms shared by the placements: -(removed part) and the squares of the
  // rim differences and of the ring's rows.
  Eigen::ArrayXd dA0, dB0;
  Eigen::ArrayXXd rim_sq, ring_sq;  ///< k x (at least) #rim, #verts
  Accumulator acc;
  Eigen::ArrayXd merged, lx_u, xu;
  Eigen::VectorXd sorted;  ///< a sorted estimate (placement margin)
  std::vector<FirstOrder> placements;  ///< per placement
  std::vector<double> placement_cost;  ///< screened marginal cost per placement
  // correct(): C = (L' - l M') X on S and W = L'_SS^-1 C.
  Eigen::MatrixXd C, W;
  Eigen::LDLT<Eigen::MatrixXd> ldlt0;
};

/// Relative gap below which consecutive eigenvalues are treated as one eigenspace.
constexpr double kClusterGap = 1e-3;

/// A vertex with more alive faces than this has a high valence. Every collapse next
/// to one changes the star of all its edges, and an edge's estimate sums over its
/// star, so the eager scheme costs O(valence^2) per collapse (a 5,000-valence fan
/// disk: hours). At such a vertex instead (issue 12 item 7; near-linear: that fan
/// halves in 2 s):
///  - its edges are re-estimated when they reach the top of the queue with a changed
///    star (a stamp per vertex), not after every collapse nearby;
///  - only the placement leaving it in place is tried, whose estimate sums over the
///    faces of the other end alone (changed_end());
///  - no local correction (its dense system would have the size of the ring), and it
///    stays out of the neighbours' local systems.
/// Ordinary meshes stay below it, and their results do not change (sphere.obj -> 200
/// reaches valence 37).
constexpr int kHighValence = 64;

class FastPartition {
 public:
  FastPartition(EditMesh& mesh, ProjectionTracker& tracker, const std::vector<int>& labels,
                const SimplifyOptions& options, PartitionWork& work)
      : mesh_(mesh), tracker_(tracker), labels_(labels), options_(options), work_(work) {
    cheap_legality_ = options.legality;
    cheap_legality_.check_input_surface = false;
  }

  void run() {
    mark_interior();
    refresh();
    if (!work_.has_reference) {
      work_.lambda_in = lambda_;
      work_.has_reference = true;
      update_base_cost();
    }
    if (lambda_.size() == 0) {
      work_.exhausted = true;
      return;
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
          return;
        }
        rebuild_candidates();
        continue;
      }
      commit(u, v, alpha);
      if (options_.rescore_every > 0 && ++since_rescore_ >= options_.rescore_every) {
        since_rescore_ = 0;
        rebuild_candidates();
      }
      if (work_.alive <= refresh_at_ && work_.done < work_.budget && work_.alive > work_.floor) {
        refresh();
        if (lambda_.size() == 0) {
          work_.exhausted = true;
          return;
        }
        // Re-estimate everything in the fresh basis (keeping the old shifts and only
        // re-keying is cheaper but was measured worse in session 2).
        rebuild_candidates();
      }
    }
  }

 private:
  bool inside(Index v) const { return labels_[v] == work_.id; }
  /// May (a, b) be collapsed here: both inside and, in an interior-only pass, both
  /// away from the partition's border (all their neighbours inside).
  bool eligible(Index a, Index b) const {
    return inside(a) && inside(b) && (!work_.interior_only || (interior_[slot(a)] && interior_[slot(b)]));
  }
  /// Interior-only passes: marks the vertices whose neighbours all lie inside. A
  /// collapse of two such vertices keeps the merged one interior and touches nothing
  /// outside, so partitions in such a pass can run side by side, adjacent or not.
  void mark_interior() {
    if (!work_.interior_only) return;
    interior_.assign(work_.vertices.size(), 0);
    for (size_t i = 0; i < work_.vertices.size(); ++i) {
      const Index v = work_.vertices[i];
      interior_[i] = mesh_.vertex_alive(v) && interior_vertex(mesh_, labels_, v);
    }
  }
  bool inside_face(Index f) const {
    const auto& t = mesh_.face(f);
    return inside(t[0]) && inside(t[1]) && inside(t[2]);
  }
  int slot(Index v) const {
    if (work_.slot_of) return (*work_.slot_of)[v];
    return static_cast<int>(std::lower_bound(work_.vertices.begin(), work_.vertices.end(), v) -
                            work_.vertices.begin());
  }

  /// More than kHighValence alive faces at v (counts at most that many).
  bool high_valence(Index v) const {
    int faces = 0;
    for (Index f : mesh_.star(v))
      if (mesh_.face_alive(f) && ++faces > kHighValence) return true;
    return false;
  }
  bool high_valence_edge(Index u, Index v) const { return high_valence(u) || high_valence(v); }
  /// Changes whenever the star of u or of v changes (commit() bumps the stamps).
  unsigned star_stamp(Index u, Index v) const {
    return star_stamp_[slot(u)] + star_stamp_[slot(v)];
  }

  /// mesh_.neighbors(v, out), in the same order, in O(valence) rather than its
  /// O(valence^2) at a high-valence vertex.
  void neighbors(Index v, std::vector<Index>& out) {
    if (!high_valence(v)) {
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

  /// Exact eigenpairs of the current partition operator; Phi rows by slot.
  void refresh() {
    const auto& verts = work_.vertices;
    std::vector<int> local;
    const Mesh sub = partition_submesh(mesh_, work_, local);
    const int n = sub.num_vertices();
    phi_ = RowMatrix::Zero(static_cast<Eigen::Index>(verts.size()), 0);
    Y_.resize(0, 0);
    basis_changed();
    lambda_.resize(0);
    refresh_at_ = static_cast<Index>(std::floor((1.0 - options_.refresh_fraction) * work_.alive));
    if (n < 3) return;
    const int k = std::min(options_.k, n - 1);
    const EigenPairs e = generalized_eigs(cotan_laplacian(sub), barycentric_mass(sub), k);
    ++work_.eigensolves;
    lambda_ = e.values;
    update_clusters();
    phi_ = RowMatrix::Zero(static_cast<Eigen::Index>(verts.size()), k);
    for (size_t i = 0; i < verts.size(); ++i)
      if (local[i] >= 0) phi_.row(static_cast<Eigen::Index>(i)) = e.vectors.row(local[i]);
    if (work_.has_reference && work_.lambda_in.size() > k) work_.lambda_in.conservativeResize(k);
    update_base_cost();
    Y_ = Eigen::MatrixXd::Identity(k, k);
    since_flush_ = 0;
    basis_changed();
    flush_every_ = std::max<int>(32, static_cast<int>(verts.size()) / std::max(1, k));
  }

  /// Current Ritz vector entries at a slot.
  /// (Cached until the basis changes: a commit touches O(1) rows but rotates all.)
  Eigen::Ref<const Eigen::RowVectorXd> ritz(int s) const {
    if (cache_stamp_[s] != epoch_) {
      SPECSIMP_ASSERT(!read_only_, "Ritz row not cached before a parallel estimate");
      cache_.row(s).noalias() = phi_.row(s) * Y_;
      cache_stamp_[s] = epoch_;
    }
    return cache_.row(s);
  }
  /// Fills the ritz() cache for every slot, so that ritz() only reads (parallel use).
  void warm_cache() {
    for (Eigen::Index i = 0; i < phi_.rows(); ++i) ritz(static_cast<int>(i));
  }
  void basis_changed() {
    ++epoch_;
    if (cache_.rows() != phi_.rows() || cache_.cols() != phi_.cols()) {
      cache_.resize(phi_.rows(), phi_.cols());
      cache_stamp_.assign(static_cast<size_t>(phi_.rows()), epoch_ - 1);
    }
  }

  /// Applies the accumulated rotation to the stored rows.
  void flush() {
    phi_ = (phi_ * Y_).eval();
    Y_ = Eigen::MatrixXd::Identity(Y_.rows(), Y_.cols());
    since_flush_ = 0;
    basis_changed();
  }

  /// base_cost_ = cost of the current spectrum against Lambda_in (changes only when
  /// lambda_ does: refresh and commit).
  void update_base_cost() {
    base_cost_ = work_.has_reference ? spectral_cost(work_.lambda_in, lambda_) : 0.0;
    const Eigen::VectorXd& in = work_.lambda_in;
    abs_in_ = in.cwiseAbs();
    sqrt_in_ = abs_in_.cwiseSqrt();
  }

  /// spectral_cost(lambda_in, lambda_ + d) - base_cost_ without temporaries, the key
  /// of a placement with shifts d (levd() of metrics.cpp with sqrt|lambda_in| cached).
  double shifted_cost(const double* d) const {
    const Eigen::VectorXd& in = work_.lambda_in;
    const Eigen::Index k = std::min(in.size(), lambda_.size());
    if (k == 0) return 0.0 - base_cost_;
    double sum = 0.0;
    if (options_.cost == SpectralCost::L2) {
      for (Eigen::Index i = 0; i < k; ++i) sum += (in[i] - (lambda_[i] + d[i])) * (in[i] - (lambda_[i] + d[i]));
      return sum - base_cost_;
    }
    double scale = abs_in_.head(k).maxCoeff();
    for (Eigen::Index i = 0; i < k; ++i) scale = std::max(scale, std::abs(lambda_[i] + d[i]));
    const double tiny = 1e-10 * scale;
    for (Eigen::Index i = 0; i < k; ++i) {
      const double b = std::abs(lambda_[i] + d[i]);
      const double sa = abs_in_[i] <= tiny ? 0.0 : sqrt_in_[i], sb = b <= tiny ? 0.0 : std::sqrt(b);
      const double den = sa + sb;
      if (den > 0) sum += (sa - sb) * (sa - sb) / den;
    }
    return 0.5 * sum - base_cost_;
  }

  double spectral_cost(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return options_.cost == SpectralCost::Levd ? levd(a, b) : l2_distance(a, b);
  }

  /// For a collapse (u, v, alpha) that leaves a high-valence end where it is (alpha 0
  /// keeps u's position and Ritz row, 1 keeps v's) while the other end has an ordinary
  /// valence: that other end. Only the faces around it change, so the star's terms
  /// (differences after - before) may be summed over them alone, in O(its valence)
  /// instead of O(the high valence). -1 otherwise.
  Index changed_end(Index u, Index v, double alpha) const {
    if (alpha == 0.0 && high_valence(u) && !high_valence(v)) return v;
    if (alpha == 1.0 && high_valence(v) && !high_valence(u)) return u;
    return -1;
  }

  /// Faces of the partition around u and v (each once): u's, then those of v without
  /// u (an alive face with u is in u's list). With only >= 0 (u or v, changed_end()):
  /// the faces around it.
  void star_faces(Index u, Index v, std::vector<Index>& out, Index only = -1) const {
    out.clear();
    for (Index f : mesh_.star(only >= 0 ? only : u))
      if (mesh_.face_alive(f) && inside_face(f)) out.push_back(f);
    if (only >= 0) return;
    for (Index f : mesh_.star(v)) {
      if (!mesh_.face_alive(f) || !inside_face(f)) continue;
      const auto& t = mesh_.face(f);
      if (t[0] != u && t[1] != u && t[2] != u) out.push_back(f);
    }
  }

  /// Adds the change of the projected matrices, (Q Phi)^T L' (Q Phi) - Phi^T L Phi and
  /// the same for M, to A and B (k x k): sums of per-edge and per-vertex terms around
  /// u and v.
  void accumulate_projected(Index u, Index v, double alpha, Scratch& sc, Eigen::MatrixXd& A,
                            Eigen::MatrixXd& B) const {
    prepare_star(u, v, sc, false, changed_end(u, v, alpha));
    collapsed_star(u, v, alpha, sc);
    add_terms(sc, 0, lambda_.size(), A, B);
  }

  /// Adds the change of the projected matrices restricted to the basis vectors
  /// [start, start + len) to A and B (len x len), from the star's terms:
  /// sum over edges of w (x_a - x_b)(x_a - x_b)^T and over vertices of m x x^T, the
  /// edges and masses after the collapse minus those before.
  static void add_terms(const Scratch& sc, Eigen::Index start, Eigen::Index len, Eigen::MatrixXd& A,
                        Eigen::MatrixXd& B) {
    using Segment = Eigen::Map<const Eigen::VectorXd>;
    auto row = [&](const double* r) { return Segment(r + start, len); };
    Eigen::VectorXd d(len);
    auto edge = [&](double w, const double* ra, const double* rb) {
      if (w == 0.0) return;
      d = row(ra) - row(rb);
      A.noalias() += w * d * d.transpose();
    };
    auto vertex = [&](double m, const double* r) {
      if (m == 0.0) return;
      B.noalias() += m * row(r) * row(r).transpose();
    };
    const double* ru = sc.rows[0];
    const double* rv = sc.rows[1];
    const double* rm = sc.merged.data();
    const size_t n = sc.verts.size();
    edge(-sc.spoke_u0[1], ru, rv);
    for (size_t c = 2; c < n; ++c) {
      edge(-sc.spoke_u0[c], ru, sc.rows[c]);
      edge(-sc.spoke_v0[c], rv, sc.rows[c]);
      edge(sc.spoke1[c], rm, sc.rows[c]);
      vertex(sc.mass1[c] - sc.mass0[c], sc.rows[c]);
    }
    for (size_t e = 0; e < sc.rim.size(); ++e)
      edge(sc.rim_w1[e] - sc.rim_w0[e], sc.rows[sc.rim[e].first], sc.rows[sc.rim[e].second]);
    vertex(-sc.mass0[0], ru);
    vertex(-sc.mass0[1], rv);
    vertex(sc.mass1[0], rm);
  }

  /// The partition faces around u and v (each once) as local vertex ids, the star's
  /// edge weights and masses before the collapse, and (with diagonal) the terms of the
  /// first-order estimates that every placement shares. only: see star_faces() (the
  /// placements must then be those of changed_end()).
  void prepare_star(Index u, Index v, Scratch& sc, bool diagonal, Index only = -1) const {
    const Eigen::Index k = lambda_.size();
    star_faces(u, v, sc.faces, only);
    sc.partial = only >= 0;
    sc.star.clear();
    sc.verts.assign({u, v});
    sc.rim.clear();
    sc.rim_next.clear();
    sc.star_id.clear(work_.vertices.size());
    sc.star_id.set(slot(u), 0);
    sc.star_id.set(slot(v), 1);
    auto local = [&](Index w) {
      const int s = slot(w), id = sc.star_id.find(s);
      if (id >= 0) return id;
      sc.star_id.set(s, static_cast<int>(sc.verts.size()));
      sc.verts.push_back(w);
      sc.rim_head.push_back(-1);
      return static_cast<int>(sc.verts.size() - 1);
    };
    sc.rim_head.assign(2, -1);
    // Index of the rim edge (a, b) in sc.rim, appended when new.
    auto rim_edge = [&](int a, int b) {
      const std::pair<int, int> e(std::min(a, b), std::max(a, b));
      for (int r = sc.rim_head[e.first]; r >= 0; r = sc.rim_next[r])
        if (sc.rim[r] == e) return r;
      sc.rim.push_back(e);
      sc.rim_next.push_back(sc.rim_head[e.first]);
      sc.rim_head[e.first] = static_cast<int>(sc.rim.size() - 1);
      return static_cast<int>(sc.rim.size() - 1);
    };
    for (Index f : sc.faces) {
      Scratch::StarFace sf;
      sf.t = mesh_.face(f);
      bool has_u = false, has_v = false;
      sf.merged_corner = 0;
      for (int c = 0; c < 3; ++c) {
        sf.id[c] = local(sf.t[c]);
        if (sf.id[c] < 2) sf.merged_corner = c;
        has_u |= sf.t[c] == u;
        has_v |= sf.t[c] == v;
      }
      sf.removed = has_u && has_v;
      sf.rim = -1;
      if (!sf.removed) {
        sf.rim = rim_edge(sf.id[(sf.merged_corner + 1) % 3], sf.id[(sf.merged_corner + 2) % 3]);
      }
      sc.star.push_back(sf);
    }
    const size_t n = sc.verts.size();
    sc.rows.resize(n);
    for (size_t i = 0; i < n; ++i) sc.rows[i] = ritz(slot(sc.verts[i])).data();
    sc.spoke_u0.assign(n, 0.0);
    sc.spoke_v0.assign(n, 0.0);
    sc.mass0.assign(n, 0.0);
    sc.rim_w0.assign(sc.rim.size(), 0.0);
    for (const auto& sf : sc.star) {
      Eigen::Vector3d w;
      double third;
      face_terms(mesh_.position(sf.t[0]), mesh_.position(sf.t[1]), mesh_.position(sf.t[2]), w, third);
      for (int c = 0; c < 3; ++c) {
        sc.mass0[sf.id[c]] += third;
        // the edge opposite corner c
        const int a = sf.id[(c + 1) % 3], b = sf.id[(c + 2) % 3];
        const int lo = std::min(a, b), hi = std::max(a, b);
        if (lo == 0)
          sc.spoke_u0[hi] += w[c];
        else if (lo == 1)
          sc.spoke_v0[hi] += w[c];
        else
          sc.rim_w0[sf.rim] += w[c];  // only a kept face has an edge away from u and v
      }
    }
    if (!diagonal) return;
    const ConstRow xu(sc.rows[0], k), xv(sc.rows[1], k);
    sc.dA0 = -sc.spoke_u0[1] * (xu - xv).square();
    sc.dB0 = -sc.mass0[0] * xu.square() - sc.mass0[1] * xv.square();
    if (sc.ring_sq.rows() != k || sc.ring_sq.cols() < static_cast<Eigen::Index>(n))
      sc.ring_sq.resize(k, std::max<Eigen::Index>(static_cast<Eigen::Index>(n), 32));  // grows only
    // One pass over the k entries per ring vertex.
    double* dA0 = sc.dA0.data();
    const double* pu = sc.rows[0];
    const double* pv = sc.rows[1];
    for (size_t c = 2; c < n; ++c) {
      const double* x = sc.rows[c];
      double* x2 = &sc.ring_sq(0, static_cast<Eigen::Index>(c));
      const double wu = sc.spoke_u0[c], wv = sc.spoke_v0[c];
      for (Eigen::Index i = 0; i < k; ++i) {
        if (wu != 0.0) dA0[i] -= wu * ((pu[i] - x[i]) * (pu[i] - x[i]));
        if (wv != 0.0) dA0[i] -= wv * ((pv[i] - x[i]) * (pv[i] - x[i]));
        x2[i] = x[i] * x[i];
      }
    }
    if (sc.rim_sq.rows() != k || sc.rim_sq.cols() < static_cast<Eigen::Index>(sc.rim.size()))
      sc.rim_sq.resize(k, std::max<Eigen::Index>(static_cast<Eigen::Index>(sc.rim.size()), 32));
    for (size_t e = 0; e < sc.rim.size(); ++e)
      sc.rim_sq.col(static_cast<Eigen::Index>(e)) =
          (ConstRow(sc.rows[sc.rim[e].first], k) - ConstRow(sc.rows[sc.rim[e].second], k)).square();
  }

  /// The star after collapsing (u, v) at alpha (prepare_star first): the merged row,
  /// the weights of its spokes and of the rim, and the masses.
  void collapsed_star(Index u, Index v, double alpha, Scratch& sc) const {
    const Eigen::Index k = lambda_.size();
    const Eigen::Vector3d p = mesh_.merged_position(u, v, alpha);
    sc.merged = (1.0 - alpha) * ConstRow(sc.rows[0], k) + alpha * ConstRow(sc.rows[1], k);
    const size_t n = sc.verts.size();
    sc.spoke1.assign(n, 0.0);
    sc.mass1.assign(n, 0.0);
    sc.rim_w1.assign(sc.rim.size(), 0.0);
    for (const auto& sf : sc.star) {
      if (sf.removed) continue;
      const int cm = sf.merged_corner, ca = (cm + 1) % 3, cb = (cm + 2) % 3;
      std::array<const Eigen::Vector3d*, 3> x;
      for (int c = 0; c < 3; ++c) x[c] = c == cm ? &p : &mesh_.position(sf.t[c]);
      Eigen::Vector3d w;
      double third;
      face_terms(*x[0], *x[1], *x[2], w, third);
      sc.spoke1[sf.id[ca]] += w[cb];  // edge (merged, a) is opposite corner b
      sc.spoke1[sf.id[cb]] += w[ca];
      sc.rim_w1[sf.rim] += w[cm];
      sc.mass1[0] += third;
      sc.mass1[sf.id[ca]] += third;
      sc.mass1[sf.id[cb]] += third;
    }
  }

  /// First-order estimate of the eigenvalues after collapsing (u, v) at alpha
  /// (prepare_star first): lambda_i' ~ lambda_i + dA_ii - lambda_i dB_ii in the basis
  /// that diagonalises the perturbation inside each cluster.
  void first_order(Index u, Index v, double alpha, Scratch& sc, FirstOrder& out) const {
    const Eigen::Index k = lambda_.size();
    collapsed_star(u, v, alpha, sc);
    Accumulator& acc = sc.acc;
    acc.dA = sc.dA0;
    acc.dB = sc.dB0 + sc.mass1[0] * sc.merged.square();
    // Row of L' X at the merged vertex, its diagonal entry and mass (vertex correction).
    sc.lx_u.setZero(k);
    double d_u = 0.0;
    const double m_u = sc.mass1[0];
    // One pass over the k entries per ring vertex (the spoke's terms together).
    const double* merged = sc.merged.data();
    double* dA = acc.dA.data();
    double* dB = acc.dB.data();
    double* lx = sc.lx_u.data();
    for (size_t c = 2; c < sc.verts.size(); ++c) {
      const double w = sc.spoke1[c];
      if (w != 0.0) {
        const double* x = sc.rows[c];
        for (Eigen::Index i = 0; i < k; ++i) {
          const double d = merged[i] - x[i];
          dA[i] += w * (d * d);
          lx[i] += w * d;
        }
        d_u += w;
      }
      const double dm = sc.mass1[c] - sc.mass0[c];
      if (dm != 0.0) {
        const double* x2 = &sc.ring_sq(0, static_cast<Eigen::Index>(c));
        for (Eigen::Index i = 0; i < k; ++i) dB[i] += dm * x2[i];
      }
    }
    for (size_t e = 0; e < sc.rim.size(); ++e)
      acc.dA += (sc.rim_w1[e] - sc.rim_w0[e]) * sc.rim_sq.col(static_cast<Eigen::Index>(e));
    acc.bA.resize(clusters_.size());
    acc.bB.resize(clusters_.size());
    for (size_t ci = 0; ci < clusters_.size(); ++ci) {
      acc.bA[ci].setZero(clusters_[ci].second, clusters_[ci].second);
      acc.bB[ci].setZero(clusters_[ci].second, clusters_[ci].second);
      add_terms(sc, clusters_[ci].first, clusters_[ci].second, acc.bA[ci], acc.bB[ci]);
    }
    Eigen::ArrayXd& a = out.a;
    Eigen::ArrayXd& b = out.b;
    a = lambda_.array() + acc.dA;
    b = 1.0 + acc.dB;
    out.rotations.resize(clusters_.size());
    for (size_t ci = 0; ci < clusters_.size(); ++ci) {
      // (Nearly) repeated eigenvalues: first-order theory needs the eigenvectors that
      // diagonalise the perturbation inside the cluster.
      const auto [start, len] = clusters_[ci];
      const double lc = lambda_.segment(start, len).mean();
      const Eigen::MatrixXd Mc = acc.bA[ci] - lc * acc.bB[ci];
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (Mc + Mc.transpose()));
      Eigen::MatrixXd& R = out.rotations[ci];
      R = es.info() == Eigen::Success ? es.eigenvectors() : Eigen::MatrixXd::Identity(len, len);
      Eigen::MatrixXd Ac = acc.bA[ci];
      Ac.diagonal() += lambda_.segment(start, len);
      Eigen::MatrixXd Bc = acc.bB[ci];
      Bc.diagonal().array() += 1.0;
      a.segment(start, len) = (R.transpose() * Ac * R).diagonal().array();
      b.segment(start, len) = (R.transpose() * Bc * R).diagonal().array();
    }
    out.est = (a - lambda_.array() * (b - 1.0)).matrix();
    // Screening estimate: first order plus the one-vertex Schur step at the merged
    // vertex, lambda_i <- (a_i - c_i^2 / (d_u - l m_u)) / b_i, c_i = (L' x_i)_u - l m_u x_iu.
    Eigen::ArrayXd& xu = sc.xu;
    xu = sc.merged;
    for (size_t ci = 0; ci < clusters_.size(); ++ci) {
      const auto [start, len] = clusters_[ci];
      xu.segment(start, len) = (out.rotations[ci].transpose() * xu.segment(start, len).matrix()).array();
      sc.lx_u.segment(start, len) = (out.rotations[ci].transpose() * sc.lx_u.segment(start, len).matrix()).array();
    }
    out.screen = out.est;
    if (m_u > 0 && !sc.partial)  // a partial star lacks most of the merged vertex's row
      for (Eigen::Index i = 0; i < k; ++i) {
        const double l = out.est[i], den = d_u - l * m_u;
        if (!(den > 0) || !(b[i] > 0)) continue;
        const double c = sc.lx_u[i] - l * m_u * xu[i];
        out.screen[i] = (a[i] - c * c / den) / b[i];
      }
  }

  /// Groups of consecutive eigenvalues closer than kClusterGap (one eigenspace).
  void update_clusters() {
    clusters_.clear();
    const Eigen::Index k = lambda_.size();
    for (Eigen::Index i = 0; i < k;) {
      Eigen::Index j = i;
      while (j + 1 < k && std::abs(lambda_[j + 1] - lambda_[j]) <=
                              kClusterGap * std::max(std::abs(lambda_[j + 1]), 1e-12 * std::abs(lambda_[k - 1])))
        ++j;
      if (j > i) clusters_.emplace_back(static_cast<int>(i), static_cast<int>(j - i + 1));
      i = j + 1;
    }
  }

  /// Adds one triangle of the collapsed neighbourhood (corner positions x) to the
  /// local system: lumped masses, L'_SS and the rows of L' X on S.
  void add_local_triangle(const LocalTriangle& tri, const std::array<const Eigen::Vector3d*, 3>& x,
                          Scratch& sc, LocalSystem& ls) const {
    const auto& t = tri.t;
    const auto& in = tri.in;
    Eigen::Vector3d w;
    double third;
    face_terms(*x[0], *x[1], *x[2], w, third);
    for (int c = 0; c < 3; ++c) {
      if (in[c] >= 0) ls.m[in[c]] += third;
      // edge opposite corner c joins corners a, b
      const int a = (c + 1) % 3, b = (c + 2) % 3;
      if (in[a] < 0 && in[b] < 0) continue;
      if (in[a] >= 0)
        sc.diff = ls.X.row(in[a]);
      else
        sc.diff = ritz(slot(t[a]));
      if (in[b] >= 0)
        sc.diff -= ls.X.row(in[b]);
      else
        sc.diff -= ritz(slot(t[b]));
      const Eigen::RowVectorXd& diff = sc.diff;
      if (in[a] >= 0) {
        ls.LX.row(in[a]) += w[c] * diff;
        ls.D(in[a], in[a]) += w[c];
      }
      if (in[b] >= 0) {
        ls.LX.row(in[b]) -= w[c] * diff;
        ls.D(in[b], in[b]) += w[c];
      }
      if (in[a] >= 0 && in[b] >= 0) {
        ls.D(in[a], in[b]) -= w[c];
        ls.D(in[b], in[a]) -= w[c];
      }
    }
  }

  /// Builds the LocalSystem of the collapse (u <- v, alpha) without touching the mesh.
  /// S leaves out high-valence ring vertices: their hat functions would bring in all
  /// their faces (a smaller enrichment, the same kind of correction).
  /// The topology and the terms of the triangles away from the merged vertex do not
  /// depend on alpha: they are kept in sc (sc.base) for the other placements of (u, v).
  void assemble_local(Index u, Index v, double alpha, Scratch& sc, LocalSystem& ls) const {
    const Eigen::Index k = lambda_.size();
    if (!(sc.topo_valid && sc.topo_u == u && sc.topo_v == v)) {
      LocalSystem& base = sc.base;
      auto ren = [u, v](Index w) { return w == v ? u : w; };
      base.S.clear();
      base.S.push_back(u);
      sc.in_S.clear(work_.vertices.size());
      sc.in_S.set(slot(u), 0);
      for (Index c : {u, v})
        for (Index f : mesh_.star(c)) {
          if (!mesh_.face_alive(f)) continue;
          for (Index w : mesh_.face(f))
            if (w != u && w != v && inside(w) && sc.in_S.find(slot(w)) < 0 && !high_valence(w)) {
              sc.in_S.set(slot(w), static_cast<int>(base.S.size()));
              base.S.push_back(w);
            }
        }
      auto index_in_S = [&](Index w) { return inside(w) ? sc.in_S.find(slot(w)) : -1; };
      // Faces touching S after the collapse (u's star includes v's).
      sc.local_faces.clear();
      for (Index a : base.S)
        for (Index c : (a == u ? std::array<Index, 2>{u, v} : std::array<Index, 2>{a, a}))
          for (Index f : mesh_.star(c))
            if (mesh_.face_alive(f) && inside_face(f)) sc.local_faces.push_back(f);
      std::sort(sc.local_faces.begin(), sc.local_faces.end());
      sc.local_faces.erase(std::unique(sc.local_faces.begin(), sc.local_faces.end()),
                           sc.local_faces.end());
      const Eigen::Index m = static_cast<Eigen::Index>(base.S.size());
      base.X.setZero(m, k);  // row 0 (the merged vertex) is set per placement
      for (Eigen::Index i = 1; i < m; ++i) base.X.row(i) = ritz(slot(base.S[i]));
      base.LX.setZero(m, k);
      base.D.setZero(m, m);
      base.m.setZero(m);
      sc.tris.clear();
      for (Index f : sc.local_faces) {
        const auto& ft = mesh_.face(f);
        bool has_u = false, has_v = false;
        for (int c = 0; c < 3; ++c) {
          has_u |= ft[c] == u;
          has_v |= ft[c] == v;
        }
        if (has_u && has_v) continue;  // removed by the collapse
        LocalTriangle tri;
        for (int c = 0; c < 3; ++c) {
          tri.t[c] = ren(ft[c]);
          tri.in[c] = index_in_S(tri.t[c]);
        }
        if (has_u || has_v) {
          sc.tris.push_back(tri);  // moves with the merged vertex
        } else {
          const std::array<const Eigen::Vector3d*, 3> x = {
              &mesh_.position(tri.t[0]), &mesh_.position(tri.t[1]), &mesh_.position(tri.t[2])};
          add_local_triangle(tri, x, sc, base);
        }
      }
      sc.topo_u = u;
      sc.topo_v = v;
      sc.topo_valid = true;
    }
    const Eigen::Vector3d p = mesh_.merged_position(u, v, alpha);
    ls.S = sc.base.S;
    ls.X = sc.base.X;
    ls.X.row(0) = (1.0 - alpha) * ritz(slot(u)) + alpha * ritz(slot(v));
    ls.LX = sc.base.LX;
    ls.D = sc.base.D;
    ls.m = sc.base.m;
    for (const LocalTriangle& tri : sc.tris) {
      std::array<const Eigen::Vector3d*, 3> x;
      for (int c = 0; c < 3; ++c) x[c] = tri.t[c] == u ? &p : &mesh_.position(tri.t[c]);
      add_local_triangle(tri, x, sc, ls);
    }
  }

  /// Corrects first-order estimates with the local enrichment: per eigenvalue, one
  /// Schur-complement step over the hat functions of S,
  ///   lambda_i <- (a_ii - c^T (D - l M_SS)^-1 c) / b_ii, c = (L' - l M') x_i on S,
  /// D = L'_SS. For the low frequencies (l M_SS small against D) one factorization of D
  /// serves every l through (D - l M)^-1 ~ D^-1 + l D^-1 M D^-1 (error O((l m / d)^2));
  /// higher ones factor D - l M_SS. Columns are in the basis of first_order() (its
  /// rotations inside clusters).
  void correct(Index u, Index v, double alpha, FirstOrder& fo, Scratch& sc) const {
    const Eigen::ArrayXd& a = fo.a;
    const Eigen::ArrayXd& b = fo.b;
    Eigen::VectorXd& lambda = fo.est;
    assemble_local(u, v, alpha, sc, sc.local);
    LocalSystem& ls = sc.local;
    for (size_t ci = 0; ci < clusters_.size(); ++ci) {
      const auto [start, len] = clusters_[ci];
      ls.X.middleCols(start, len) = (ls.X.middleCols(start, len) * fo.rotations[ci]).eval();
      ls.LX.middleCols(start, len) = (ls.LX.middleCols(start, len) * fo.rotations[ci]).eval();
    }
    auto positive = [](const Eigen::LDLT<Eigen::MatrixXd>& f) {
      return f.info() == Eigen::Success && (f.vectorD().array() > 0).all();
    };
    sc.ldlt0.compute(ls.D);
    const bool have0 = positive(sc.ldlt0);
    const double stiffness = ls.D.diagonal().minCoeff();
    const double mass = ls.m.maxCoeff();
    const Eigen::Index k = lambda.size();
    // C = (L' - l M') X on S, one column per eigenvalue; W = D^-1 C.
    sc.C = ls.LX - (ls.m.asDiagonal() * ls.X) * lambda.asDiagonal();
    if (have0) sc.W = sc.ldlt0.solve(Eigen::MatrixXd(sc.C));
    for (Eigen::Index i = 0; i < k; ++i) {
      const double l = lambda[i];
      if (!(b[i] > 0)) continue;
      double corr;
      if (have0 && l * mass <= 0.1 * stiffness) {
        const auto w = sc.W.col(i);
        corr = sc.C.col(i).dot(w) + l * w.dot(ls.m.cwiseProduct(w));
      } else {
        Eigen::MatrixXd D = ls.D;
        D.diagonal() -= l * ls.m;
        const Eigen::LDLT<Eigen::MatrixXd> ldlt(D);
        if (!positive(ldlt)) continue;  // not positive definite at this l: keep first order
        const Eigen::VectorXd c = sc.C.col(i);
        corr = c.dot(ldlt.solve(c));
      }
      if (std::isfinite(corr)) lambda[i] = (a[i] - corr) / b[i];
    }
  }

  static uint64_t key(Index u, Index v) {
    return (static_cast<uint64_t>(std::min(u, v)) << 32) | static_cast<uint32_t>(std::max(u, v));
  }

  /// Legality and estimated eigenvalue shifts of every placement of edge (u < v);
  /// with_correction false: first order only (screening). Reads the mesh only, so
  /// candidates can be estimated in parallel.
  void estimate_candidate(Index u, Index v, Candidate& c, Scratch& sc,
                          bool with_correction) const {
    sc.topo_valid = false;  // the mesh may have changed since the last candidate
    c.u = u;
    c.v = v;
    const Eigen::Index k = lambda_.size();
    const auto& alphas = options_.placements;
    c.delta.resize(k, static_cast<Eigen::Index>(alphas.size()));
    c.legal.assign(alphas.size(), 0);
    c.valid = false;
    c.stamp = star_stamp(u, v);
    c.corrected = with_correction || !options_.local_correction;
    // A screening estimate skips the legality checks (a good part of its cost): the
    // candidate is checked when it reaches the top of the queue and is corrected.
    // The cheap rules here; the input-surface rule (closest-point queries) only for the
    // placement about to be committed (select()).
    const bool check = c.corrected;
    const Eigen::Index np = static_cast<Eigen::Index>(alphas.size());
    sc.placements.resize(alphas.size());
    if (check && mesh_.check_topology(u, v, cheap_legality_) != CollapseCheck::Legal) return;
    // At a high-valence end: only the placement leaving it in place, if there is one
    // (its estimate costs O(the other end's valence), changed_end()).
    Index only = -1;
    for (double a : alphas)
      if (only < 0) only = changed_end(u, v, a);
    for (size_t j = 0; j < alphas.size(); ++j) {
      if (only >= 0 && changed_end(u, v, alphas[j]) != only) continue;
      if (check && mesh_.check_placement(u, v, alphas[j], cheap_legality_) != CollapseCheck::Legal)
        continue;
      if (!c.valid) prepare_star(u, v, sc, true, only);
      first_order(u, v, alphas[j], sc, sc.placements[j]);
      c.legal[j] = 1;
      c.valid = true;
    }
    if (!c.valid) return;
    const bool correction =
        options_.local_correction && with_correction && !high_valence_edge(u, v);
    if (!correction) {
      for (Eigen::Index j = 0; j < np; ++j)
        if (c.legal[j]) set_shifts(c.delta.col(j), sc.placements[j].screen);
      return;
    }
    // Correct only the placements whose screened cost is near the best one: the others
    // are set aside until the edge is estimated again.
    const double margin = options_.placement_margin;
    if (margin >= 0 && np > 1) {
      double best = std::numeric_limits<double>::infinity();
      sc.placement_cost.assign(alphas.size(), best);
      for (Eigen::Index j = 0; j < np; ++j)
        if (c.legal[j]) {
          sc.sorted = sc.placements[j].screen;
          std::sort(sc.sorted.data(), sc.sorted.data() + sc.sorted.size());
          best = std::min(best, sc.placement_cost[j] = marginal_cost(sc.sorted));
        }
      for (Eigen::Index j = 0; j < np; ++j)
        if (c.legal[j] && sc.placement_cost[j] - best > margin * std::abs(best)) c.legal[j] = 0;
    }
    for (Eigen::Index j = 0; j < np; ++j)
      if (c.legal[j]) {
        correct(u, v, alphas[j], sc.placements[j], sc);
        set_shifts(c.delta.col(j), sc.placements[j].est);
      }
  }

  /// shifts = sorted(estimate) - lambda_, without temporaries.
  void set_shifts(Eigen::Ref<Eigen::VectorXd> shifts, const Eigen::VectorXd& estimate) const {
    shifts = estimate;
    std::sort(shifts.data(), shifts.data() + shifts.size());
    shifts -= lambda_;
  }

  /// L_evd(Lambda_in, estimate) - L_evd(Lambda_in, Lambda): the key of a placement.
  double marginal_cost(const Eigen::VectorXd& est) const {
    return spectral_cost(work_.lambda_in, est) - base_cost_;
  }

  /// (Re)computes the eigenvalue shifts of every legal placement of edge (u, v).
  void score_edge(Index u, Index v) {
    if (u > v) std::swap(u, v);
    auto [it, fresh] = index_.try_emplace(key(u, v), static_cast<int>(cands_.size()));
    if (fresh) cands_.push_back({});
    Candidate& c = cands_[it->second];
    const unsigned version = c.version + 1;
    estimate_candidate(u, v, c, scratch_, !options_.screening);
    c.version = version;
    if (c.valid) push(it->second);
  }

  /// Estimates every edge of the partition, in parallel (the estimates only read the
  /// mesh; each thread has its own Scratch), then fills the heap in edge order.
  void rebuild_candidates() {
    lazy_since_rebuild_ = false;
    cands_.clear();
    index_.clear();
    heap_ = {};
    std::vector<std::pair<Index, Index>> edges;
    for (Index u : work_.vertices) {
      if (!mesh_.vertex_alive(u)) continue;
      for (Index w : mesh_.neighbors(u))
        if (w > u && eligible(u, w)) edges.emplace_back(u, w);
    }
    warm_cache();
    estimate_edges(edges, cands_, 32);
    for (size_t i = 0; i < edges.size(); ++i) {
      index_.emplace(key(edges[i].first, edges[i].second), static_cast<int>(i));
      if (cands_[i].valid) push(static_cast<int>(i));
    }
  }

  /// Best placement of a candidate against the current spectrum: the marginal cost
  /// L_evd(Lambda_in, Lambda + delta) - L_evd(Lambda_in, Lambda), O(k) per placement.
  double key_of(const Candidate& c, int& best_j) const {
    double best = std::numeric_limits<double>::infinity();
    best_j = -1;
    for (size_t j = 0; j < c.legal.size(); ++j) {
      if (!c.legal[j]) continue;
      const double cost = shifted_cost(c.delta.col(static_cast<Eigen::Index>(j)).data());
      if (cost < best) {
        best = cost;
        best_j = static_cast<int>(j);
      }
    }
    return best;
  }

  void push(int index) {
    const Candidate& c = cands_[index];
    int j = -1;
    const double key = key_of(c, j);
    if (j >= 0) heap_.push({key, c.u, c.v, index, c.version});
  }

  /// Lazy greedy (thesis chapter 5, first item): the stored eigenvalue shifts are
  /// local, but their L_evd weighting moves with the partition's spectrum, so a popped
  /// entry is re-keyed against the current spectrum and pushed back when it is no
  /// longer the cheapest. Shifts are re-estimated only around each collapse.
  bool select(Index& u, Index& v, double& alpha) {
    const auto& alphas = options_.placements;
    while (!heap_.empty()) {
      const HeapEntry top = heap_.top();
      heap_.pop();
      Candidate& c = cands_[top.index];
      if (!c.valid || c.version != top.version) continue;  // superseded
      if (c.stamp != star_stamp(c.u, c.v)) {  // a high-valence edge whose star changed
        estimate_candidate(c.u, c.v, c, scratch_, !options_.screening);
        ++c.version;
        if (c.valid) push(top.index);
        continue;
      }
      if (!c.corrected) {  // screened by first order: correct it now, queue again
        estimate_candidate(c.u, c.v, c, scratch_, true);
        ++c.version;
        if (c.valid) push(top.index);
        continue;
      }
      int j = -1;
      const double key = key_of(c, j);
      if (j < 0) continue;
      if (!heap_.empty() && key > heap_.top().key + 1e-15 * (1.0 + std::abs(key))) {
        heap_.push({key, c.u, c.v, top.index, c.version});
        continue;
      }
      if (mesh_.vertex_alive(c.u) && mesh_.vertex_alive(c.v) &&
          mesh_.check_collapse(c.u, c.v, alphas[j], options_.legality) == CollapseCheck::Legal) {
        u = c.u;
        v = c.v;
        alpha = alphas[j];
        c.valid = false;
        return true;
      }
      c.legal[j] = 0;  // illegal now: changed since scored, or the input-surface rule
      c.valid = std::find(c.legal.begin(), c.legal.end(), 1) != c.legal.end();
      if (c.valid) push(top.index);
    }
    return false;
  }

  /// Collapses, updates the Ritz basis exactly (k x k Rayleigh-Ritz) and re-queues the
  /// edges whose cost changed.
  void commit(Index u, Index v, double alpha) {
    const Eigen::Index k = lambda_.size();
    Eigen::MatrixXd A = lambda_.asDiagonal(), B = Eigen::MatrixXd::Identity(k, k);
    Scratch& sc = scratch_;
    accumulate_projected(u, v, alpha, sc, A, B);
    const int su = slot(u), sv = slot(v);
    // Enriched Rayleigh-Ritz on Q Phi plus one local correction per eigenvector, at
    // its own eigenvalue (the directions of correct()):
    //   x_i + E z_i, z_i = -(D - l_i M_SS)^-1 (L' - l_i M') x_i on S (first order in l_i),
    // E the hat functions of S. A k x k problem in the basis T = [I; Z] of
    // [Q Phi, E], matching the (k + |S|)-dimensional one to ~6 digits at a fraction
    // of its cost. Without a positive definite L'_SS: plain Rayleigh-Ritz on Q Phi.
    sc.topo_valid = false;
    Eigen::MatrixXd Af = A, Bf = B;
    Eigen::MatrixXd W;  // Z = -W, |S| x k
    if (options_.local_correction && !high_valence_edge(u, v)) {
      assemble_local(u, v, alpha, sc, sc.local);
      const LocalSystem& ls = sc.local;
      const Eigen::LDLT<Eigen::MatrixXd> ldlt(ls.D);
      if (ldlt.info() == Eigen::Success && (ldlt.vectorD().array() > 0).all()) {
        const Eigen::MatrixXd LX = ls.LX;
        const Eigen::MatrixXd MX = ls.m.asDiagonal() * ls.X;
        const Eigen::MatrixXd W0 = ldlt.solve(LX - MX * lambda_.asDiagonal());
        const Eigen::MatrixXd W1 = ldlt.solve(ls.m.asDiagonal() * W0);
        W = W0 + W1 * lambda_.asDiagonal();
        const Eigen::MatrixXd LW = LX.transpose() * W, MW = MX.transpose() * W;
        Af += W.transpose() * ls.D * W - LW - LW.transpose();
        Bf += W.transpose() * ls.m.asDiagonal() * W - MW - MW.transpose();
      }
    }
    const Eigen::Index m = W.rows();
    neighbors(v, rec_neighbors_v_);
    phi_.row(su) = (1.0 - alpha) * phi_.row(su) + alpha * phi_.row(sv);
    phi_.row(sv).setZero();
    basis_changed();
    const CollapseRecord rec = mesh_.collapse(u, v, alpha);
    tracker_.apply(rec);
    work_.count_collapse();
    Eigen::VectorXd lambda_rr;
    Eigen::MatrixXd Yc;
    const bool solved = solve_rayleigh_ritz(Af, Bf, lambda_rr, Yc);
    if (solved) {
      lambda_ = lambda_rr;
      update_clusters();
      update_base_cost();
      // The true basis is phi_ * Y_ (phi_ is not rotated at every collapse, which
      // would cost O(#vertices k^2)): new basis = [phi_ Y_, E] Yrr, Yrr = [Yc; -W Yc].
      Eigen::MatrixXd Yrr(k + m, k);
      Yrr.topRows(k) = Yc;
      if (m > 0) Yrr.bottomRows(m) = -W * Yc;
      Y_ = (Y_ * Yrr.topRows(k)).eval();
      if (m > 0) {
        const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Y_);
        const Eigen::MatrixXd Yinv = lu.inverse();
        for (Eigen::Index i = 0; i < m; ++i)
          phi_.row(slot(sc.local.S[i])) += Yrr.row(k + i) * Yinv;
      }
      basis_changed();
      if (++since_flush_ >= flush_every_ || !Y_.allFinite()) flush();
    } else {
      refresh_at_ = work_.alive + 1;  // basis broke down: refresh right away
    }
    // Drop the edges of v; re-score the edges around the merged vertex and its ring
    // (their faces changed).
    for (Index w : rec_neighbors_v_) {
      auto it = index_.find(key(v, w));
      if (it != index_.end()) {
        cands_[it->second].valid = false;
        ++cands_[it->second].version;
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
      if (!high_valence(a)) {
        mesh_.neighbors(a, around_);
        for (Index b : around_)
          if (eligible(a, b) && !high_valence(b)) edges.emplace_back(std::min(a, b), std::max(a, b));
        continue;
      }
      lazy_since_rebuild_ = true;
      // Only u gains edges, those to v's neighbours: they have no candidate yet.
      if (a == u)
        for (Index b : rec_neighbors_v_)
          if (b != u && eligible(u, b) && index_.find(key(u, b)) == index_.end())
            edges.emplace_back(std::min(u, b), std::max(u, b));
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    rescore(edges);
  }

  /// The k x k generalized eigenproblem Af y = l Bf y of a commit, near (diag(lambda_),
  /// I): first-order perturbation theory,
  ///   y_j = e_j (1 - dB_jj / 2) + sum_i e_i (A_ij - l_j B_ij) / (l_j - l_i),
  ///   l_j' = A_jj - l_j dB_jj,
  /// when every rotation z_ij it gives is at most kFirstOrderRotation (B-orthonormal and
  /// Ritz to first order, errors O(z^2) until the next refresh; camel -> 250: 9 % fewer
  /// instructions, L_evd and ||C|| within +-5 % on bunny, camel, fat_dragon), Eigen's
  /// dense solver otherwise (clusters of close eigenvalues, larger changes).
  bool solve_rayleigh_ritz(const Eigen::MatrixXd& Af, const Eigen::MatrixXd& Bf,
                           Eigen::VectorXd& values, Eigen::MatrixXd& vectors) const {
    const Eigen::Index k = lambda_.size();
    constexpr double kFirstOrderRotation = 1e-3;
    {
      vectors.resize(k, k);
      values.resize(k);
      bool small = true;
      for (Eigen::Index j = 0; j < k && small; ++j) {
        const double lj = lambda_[j];
        for (Eigen::Index i = 0; i < k; ++i) {
          if (i == j) continue;
          const double r = 0.5 * ((Af(i, j) + Af(j, i)) - lj * (Bf(i, j) + Bf(j, i)));
          const double z = r / (lj - lambda_[i]);
          if (!(std::abs(z) <= kFirstOrderRotation)) {
            small = false;
            break;
          }
          vectors(i, j) = z;
        }
        vectors(j, j) = 1.0 - 0.5 * (Bf(j, j) - 1.0);
        values[j] = Af(j, j) - lj * (Bf(j, j) - 1.0);
      }
      if (small && std::is_sorted(values.data(), values.data() + k) && values.allFinite()) return true;
    }
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> rr(0.5 * (Af + Af.transpose()),
                                                                 0.5 * (Bf + Bf.transpose()));
    if (rr.info() != Eigen::Success || !rr.eigenvalues().allFinite()) return false;
    values = rr.eigenvalues().head(k);
    vectors = rr.eigenvectors();
    return true;
  }

  /// Estimates edges (u < v) into out[i] in parallel, per-thread Scratch, in edge
  /// order (deterministic). The Ritz rows the estimates read must be cached first:
  /// ritz() refuses to write while they run.
  void estimate_edges(const std::vector<std::pair<Index, Index>>& edges,
                      std::vector<Candidate>& out, size_t grain) {
    out.resize(edges.size());
    read_only_ = true;
    tbb::parallel_for(tbb::blocked_range<size_t>(0, edges.size(), grain),
                      [&](const tbb::blocked_range<size_t>& range) {
                        Scratch& sc = tls_.local();
                        for (size_t i = range.begin(); i != range.end(); ++i)
                          estimate_candidate(edges[i].first, edges[i].second, out[i], sc,
                                             !options_.screening);
                      });
    read_only_ = false;
  }

  /// Re-estimates the given edges (u < v) in parallel: the estimates read the mesh
  /// and the Ritz rows of the edges' stars, which are cached first so the
  /// parallel part only reads. Results are stored in edge order (deterministic).
  void rescore(const std::vector<std::pair<Index, Index>>& edges) {
    if (edges.size() < 8) {
      for (const auto& [a, b] : edges) score_edge(a, b);
      return;
    }
    // Warm the cache: the edges' ends and their neighbours (the stars' vertices);
    // ritz() fills a row once per basis change, so repeated vertices cost a check.
    for (const auto& [a, b] : edges)
      for (Index c : {a, b})
        for (Index f : mesh_.star(c))
          if (mesh_.face_alive(f))
            for (Index w : mesh_.face(f))
              if (inside(w)) ritz(slot(w));
    estimate_edges(edges, fresh_, 4);
    for (size_t i = 0; i < edges.size(); ++i) {
      const auto [it, added] =
          index_.try_emplace(key(edges[i].first, edges[i].second), static_cast<int>(cands_.size()));
      if (added) cands_.push_back({});
      Candidate& c = cands_[it->second];
      const unsigned version = c.version + 1;
      std::swap(c, fresh_[i]);
      c.version = version;
      if (c.valid) push(it->second);
    }
  }

  EditMesh& mesh_;
  ProjectionTracker& tracker_;
  const std::vector<int>& labels_;
  const SimplifyOptions& options_;
  PartitionWork& work_;
  LegalityOptions cheap_legality_;  ///< options_.legality without the input-surface rule
  RowMatrix phi_;              ///< Ritz vectors are phi_ * Y_, one row per partition slot
  Eigen::MatrixXd Y_;          ///< k x k accumulated Rayleigh-Ritz rotation
  int since_flush_ = 0;
  int flush_every_ = 32;
  mutable RowMatrix cache_;                 ///< ritz() rows, valid where stamp == epoch_
  mutable std::vector<unsigned> cache_stamp_;
  unsigned epoch_ = 1;
  std::vector<std::pair<int, int>> clusters_;  ///< (first index, size) of repeated eigenvalues
  Scratch scratch_;  ///< for the serial parts
  tbb::enumerable_thread_specific<Scratch> tls_;  ///< for the parallel parts
  std::vector<Candidate> fresh_;
  std::vector<char> interior_;  ///< per slot, interior-only passes
  bool read_only_ = false;  ///< inside a parallel estimate: ritz() must not write
  Eigen::VectorXd lambda_;     ///< current Ritz values
  double base_cost_ = 0.0;     ///< spectral_cost(lambda_in, lambda_)
  Eigen::VectorXd abs_in_, sqrt_in_;  ///< |lambda_in|, its square roots (shifted_cost)
  Index refresh_at_ = 0;
  int since_rescore_ = 0;
  std::vector<Candidate> cands_;
  std::unordered_map<uint64_t, int> index_;
  std::priority_queue<HeapEntry, std::vector<HeapEntry>, std::greater<HeapEntry>> heap_;
  std::vector<Index> rec_neighbors_v_;
  std::vector<unsigned> star_stamp_;  ///< per slot, bumped when the vertex's star changes
  std::vector<char> seen_;            ///< per kernel vertex, neighbors() at high valence
  bool lazy_since_rebuild_ = false;   ///< some edge was left to its stamp since the rebuild
  // commit()'s buffers (kept between collapses)
  std::vector<Index> ring_, around_;
  std::vector<std::pair<Index, Index>> edges_;
};

}  // namespace

void run_fast_partition(EditMesh& mesh, ProjectionTracker& tracker, const std::vector<int>& labels,
                        const SimplifyOptions& options, PartitionWork& work) {
  FastPartition(mesh, tracker, labels, options, work).run();
}

}  // namespace specsimp::detail
