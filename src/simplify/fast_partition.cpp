// Fast per-partition engine (issue 5; thesis chapter 5's two future-work items).
//
// The partition's first k eigenpairs (Lambda, Phi) are computed exactly once, then
// carried through the collapses: a collapse (u <- v, alpha) restricts the basis with
// its Q (row u' = (1-alpha) Phi_u + alpha Phi_v) and changes L and M only on the
// faces around u and v. In the M-orthonormal Ritz basis the new projected matrices
// are diag(Lambda) + dA and I + dB with dA, dB sums of per-face terms, so
//  - ranking a trial collapse uses the first-order estimate
//      lambda_i' ~ lambda_i + dA_ii - lambda_i dB_ii          (O(k) per face),
//  - committing one solves the k x k Rayleigh-Ritz problem and rotates Phi,
//  - an exact eigensolve refreshes (Lambda, Phi) every `refresh_fraction` collapses.
// Candidates live in a priority queue keyed by the marginal L_evd increase; an entry
// is re-scored when popped (lazy update) and edges around a collapse are re-queued.
#include <specsimp/eigen.h>
#include <specsimp/errors.h>
#include <specsimp/metrics.h>
#include <specsimp/operators.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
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
};

/// Cotangent weights of the three edges of a triangle: w[c] belongs to the edge
/// opposite corner c (Eq. 2.3, one angle per face).
inline Eigen::Vector3d face_weights(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  return {0.5 * cotangent(a, b, c), 0.5 * cotangent(b, c, a), 0.5 * cotangent(c, a, b)};
}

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

class FastPartition {
 public:
  FastPartition(EditMesh& mesh, ProjectionTracker& tracker, const std::vector<int>& labels,
                const SimplifyOptions& options, PartitionWork& work)
      : mesh_(mesh), tracker_(tracker), labels_(labels), options_(options), work_(work) {}

  void run() {
    refresh();
    if (!work_.has_reference) {
      work_.lambda_in = lambda_;
      work_.has_reference = true;
    }
    if (lambda_.size() == 0) {
      work_.exhausted = true;
      return;
    }
    rebuild_candidates();
    while (work_.done < work_.budget && work_.alive > work_.floor) {
      Index u = -1, v = -1;
      double alpha = 0.5;
      if (!select(u, v, alpha)) {
        work_.exhausted = true;
        return;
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
        rebuild_candidates();
      }
    }
  }

 private:
  bool inside(Index v) const { return labels_[v] == work_.id; }
  bool inside_face(Index f) const {
    const auto& t = mesh_.face(f);
    return inside(t[0]) && inside(t[1]) && inside(t[2]);
  }
  int slot(Index v) const {
    return static_cast<int>(std::lower_bound(work_.vertices.begin(), work_.vertices.end(), v) -
                            work_.vertices.begin());
  }

  /// Exact eigenpairs of the current partition operator; Phi rows by slot.
  void refresh() {
    const auto& verts = work_.vertices;
    std::vector<int> local(verts.size(), -1);
    std::vector<Eigen::Vector3i> tris;
    int n = 0;
    for (Index f : work_.faces) {
      if (!mesh_.face_alive(f)) continue;
      Eigen::Vector3i t;
      for (int c = 0; c < 3; ++c) {
        const int s = slot(mesh_.face(f)[c]);
        if (local[s] < 0) local[s] = n++;
        t[c] = local[s];
      }
      tris.push_back(t);
    }
    phi_ = RowMatrix::Zero(static_cast<Eigen::Index>(verts.size()), 0);
    lambda_.resize(0);
    refresh_at_ = static_cast<Index>(std::floor((1.0 - options_.refresh_fraction) * work_.alive));
    if (n < 3) return;
    Mesh sub;
    sub.V.resize(n, 3);
    sub.F.resize(static_cast<Index>(tris.size()), 3);
    for (size_t i = 0; i < verts.size(); ++i)
      if (local[i] >= 0) sub.V.row(local[i]) = mesh_.position(verts[i]).transpose();
    for (size_t i = 0; i < tris.size(); ++i) sub.F.row(static_cast<Index>(i)) = tris[i];
    const int k = std::min(options_.k, n - 1);
    const EigenPairs e = generalized_eigs(cotan_laplacian(sub), barycentric_mass(sub), k);
    ++work_.eigensolves;
    lambda_ = e.values;
    phi_ = RowMatrix::Zero(static_cast<Eigen::Index>(verts.size()), k);
    for (size_t i = 0; i < verts.size(); ++i)
      if (local[i] >= 0) phi_.row(static_cast<Eigen::Index>(i)) = e.vectors.row(local[i]);
    if (work_.has_reference && work_.lambda_in.size() > k) work_.lambda_in.conservativeResize(k);
  }

  double spectral_cost(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    return options_.cost == SpectralCost::Levd ? levd(a, b) : l2_distance(a, b);
  }

  /// Faces of the partition around u and v (each once).
  void star_faces(Index u, Index v, std::vector<Index>& out) const {
    out.clear();
    for (Index c : {u, v})
      for (Index f : mesh_.star(c))
        if (mesh_.face_alive(f) && inside_face(f) && std::find(out.begin(), out.end(), f) == out.end())
          out.push_back(f);
  }

  /// Calls fn(positions, rows, sign) for every partition face around (u, v) before
  /// (sign -1) and after (sign +1) collapsing to (1-alpha) u + alpha v.
  template <typename Fn>
  void for_each_changed_face(Index u, Index v, double alpha, Fn&& fn) {
    star_faces(u, v, faces_);
    const Eigen::Vector3d p = mesh_.merged_position(u, v, alpha);
    const Eigen::VectorXd merged_row =
        (1.0 - alpha) * phi_.row(slot(u)).transpose() + alpha * phi_.row(slot(v)).transpose();
    std::array<Eigen::Vector3d, 3> x;
    std::array<Eigen::VectorXd, 3> r;
    for (Index f : faces_) {
      const auto& t = mesh_.face(f);
      for (int c = 0; c < 3; ++c) {
        x[c] = mesh_.position(t[c]);
        r[c] = phi_.row(slot(t[c])).transpose();
      }
      fn(x, r, -1.0);
      const bool has_u = t[0] == u || t[1] == u || t[2] == u;
      const bool has_v = t[0] == v || t[1] == v || t[2] == v;
      if (has_u && has_v) continue;  // removed by the collapse
      for (int c = 0; c < 3; ++c)
        if (t[c] == u || t[c] == v) {
          x[c] = p;
          r[c] = merged_row;
        }
      fn(x, r, +1.0);
    }
  }

  /// First-order estimate of the eigenvalues after collapsing (u, v) at alpha.
  Eigen::VectorXd estimate(Index u, Index v, double alpha) {
    const Eigen::Index k = lambda_.size();
    Eigen::ArrayXd dA = Eigen::ArrayXd::Zero(k), dB = Eigen::ArrayXd::Zero(k);
    for_each_changed_face(u, v, alpha, [&](const auto& x, const auto& r, double sign) {
      const Eigen::Vector3d w = face_weights(x[0], x[1], x[2]);
      // x^T K x = sum over the face's edges of w_e (x_a - x_b)^2
      dA += sign * (w[0] * (r[1] - r[2]).array().square() + w[1] * (r[2] - r[0]).array().square() +
                    w[2] * (r[0] - r[1]).array().square());
      const double third = (x[1] - x[0]).cross(x[2] - x[0]).norm() / 6.0;
      dB += sign * third * (r[0].array().square() + r[1].array().square() + r[2].array().square());
    });
    Eigen::VectorXd estimate = (lambda_.array() + dA - lambda_.array() * dB).matrix();
    if (options_.local_correction)
      correct(u, v, alpha, lambda_.array() + dA, 1.0 + dB, estimate);
    return estimate;
  }

  /// Builds the LocalSystem of the collapse (u <- v, alpha) without touching the mesh.
  void assemble_local(Index u, Index v, double alpha, LocalSystem& ls) {
    const Eigen::Index k = lambda_.size();
    const Eigen::Vector3d p = mesh_.merged_position(u, v, alpha);
    const Eigen::VectorXd merged_row =
        (1.0 - alpha) * phi_.row(slot(u)).transpose() + alpha * phi_.row(slot(v)).transpose();
    auto ren = [u, v](Index w) { return w == v ? u : w; };
    ls.S.clear();
    ls.S.push_back(u);
    for (Index c : {u, v})
      for (Index w : mesh_.neighbors(c))
        if (w != u && w != v && inside(w) && std::find(ls.S.begin(), ls.S.end(), w) == ls.S.end())
          ls.S.push_back(w);
    const Eigen::Index m = static_cast<Eigen::Index>(ls.S.size());
    auto index_in_S = [&](Index w) {
      for (Eigen::Index i = 0; i < m; ++i)
        if (ls.S[i] == w) return static_cast<int>(i);
      return -1;
    };
    // Faces touching S after the collapse (u's star includes v's).
    local_faces_.clear();
    for (Index a : ls.S)
      for (Index c : (a == u ? std::array<Index, 2>{u, v} : std::array<Index, 2>{a, a}))
        for (Index f : mesh_.star(c))
          if (mesh_.face_alive(f) && inside_face(f)) local_faces_.push_back(f);
    std::sort(local_faces_.begin(), local_faces_.end());
    local_faces_.erase(std::unique(local_faces_.begin(), local_faces_.end()), local_faces_.end());
    ls.X = RowMatrix::Zero(m, k);
    ls.LX = RowMatrix::Zero(m, k);
    ls.D = Eigen::MatrixXd::Zero(m, m);
    ls.m = Eigen::VectorXd::Zero(m);
    for (Eigen::Index i = 0; i < m; ++i)
      if (ls.S[i] == u)
        ls.X.row(i) = merged_row.transpose();
      else
        ls.X.row(i) = phi_.row(slot(ls.S[i]));
    std::array<Index, 3> t;
    std::array<Eigen::Vector3d, 3> x;
    std::array<int, 3> in;
    for (Index f : local_faces_) {
      const auto& ft = mesh_.face(f);
      bool has_u = false, has_v = false;
      for (int c = 0; c < 3; ++c) {
        has_u |= ft[c] == u;
        has_v |= ft[c] == v;
      }
      if (has_u && has_v) continue;  // removed
      for (int c = 0; c < 3; ++c) {
        t[c] = ren(ft[c]);
        x[c] = t[c] == u ? p : mesh_.position(t[c]);
        in[c] = index_in_S(t[c]);
      }
      const Eigen::Vector3d w = face_weights(x[0], x[1], x[2]);
      const double third = (x[1] - x[0]).cross(x[2] - x[0]).norm() / 6.0;
      for (int c = 0; c < 3; ++c) {
        if (in[c] >= 0) ls.m[in[c]] += third;
        // edge opposite corner c joins corners a, b
        const int a = (c + 1) % 3, b = (c + 2) % 3;
        if (in[a] < 0 && in[b] < 0) continue;
        auto row = [&](int corner) -> Eigen::RowVectorXd {
          const Index id = t[corner];
          return in[corner] >= 0 ? Eigen::RowVectorXd(ls.X.row(in[corner]))
                                 : Eigen::RowVectorXd(phi_.row(slot(id)));
        };
        const Eigen::RowVectorXd diff = row(a) - row(b);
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
  }

  /// Corrects first-order estimates with the local enrichment: per eigenvalue, one
  /// Schur-complement step over the hat functions of S,
  ///   lambda_i <- (a_ii - c^T D^-1 c) / b_ii, c = (L' - l M') x_i on S, D = L'_SS - l M'_SS.
  void correct(Index u, Index v, double alpha, const Eigen::ArrayXd& a, const Eigen::ArrayXd& b,
               Eigen::VectorXd& lambda) {
    assemble_local(u, v, alpha, local_);
    const Eigen::Index k = lambda.size(), m = static_cast<Eigen::Index>(local_.S.size());
    for (Eigen::Index i = 0; i < k; ++i) {
      const double l = lambda[i];
      const Eigen::VectorXd c = local_.LX.col(i) - l * local_.m.cwiseProduct(local_.X.col(i));
      Eigen::MatrixXd D = local_.D;
      D.diagonal() -= l * local_.m;
      Eigen::LDLT<Eigen::MatrixXd> ldlt(D);
      if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
          (ldlt.vectorD().array() <= 0).any())
        continue;  // the local block is not positive definite at this l: keep first order
      (void)m;
      const double corr = c.dot(ldlt.solve(c));
      if (std::isfinite(corr) && b[i] > 0) lambda[i] = (a[i] - corr) / b[i];
    }
  }

  static uint64_t key(Index u, Index v) {
    return (static_cast<uint64_t>(std::min(u, v)) << 32) | static_cast<uint32_t>(std::max(u, v));
  }

  /// (Re)computes the eigenvalue shifts of every legal placement of edge (u, v).
  void score_edge(Index u, Index v) {
    if (u > v) std::swap(u, v);
    auto [it, fresh] = index_.try_emplace(key(u, v), static_cast<int>(cands_.size()));
    if (fresh) cands_.push_back({});
    Candidate& c = cands_[it->second];
    c.u = u;
    c.v = v;
    const Eigen::Index k = lambda_.size();
    const auto& alphas = options_.placements;
    c.delta.resize(k, static_cast<Eigen::Index>(alphas.size()));
    c.legal.assign(alphas.size(), 0);
    c.valid = false;
    for (size_t j = 0; j < alphas.size(); ++j) {
      if (mesh_.check_collapse(u, v, alphas[j], options_.legality) != CollapseCheck::Legal) continue;
      c.delta.col(static_cast<Eigen::Index>(j)) = estimate(u, v, alphas[j]) - lambda_;
      c.legal[j] = 1;
      c.valid = true;
    }
  }

  void rebuild_candidates() {
    cands_.clear();
    index_.clear();
    for (Index u : work_.vertices) {
      if (!mesh_.vertex_alive(u)) continue;
      for (Index w : mesh_.neighbors(u))
        if (w > u && inside(w)) score_edge(u, w);
    }
  }

  /// The candidate whose estimated spectrum is closest to Lambda_in, with the current
  /// spectrum: the stored shifts are local, the weighting of eigenvalues is global and
  /// changes with every collapse, so every candidate is re-keyed (O(k) each).
  bool select(Index& u, Index& v, double& alpha) {
    const auto& alphas = options_.placements;
    for (int attempt = 0; attempt < 64; ++attempt) {
      double best = std::numeric_limits<double>::infinity();
      int bi = -1, bj = -1;
      for (int i = 0; i < static_cast<int>(cands_.size()); ++i) {
        const Candidate& c = cands_[i];
        if (!c.valid) continue;
        for (size_t j = 0; j < alphas.size(); ++j) {
          if (!c.legal[j]) continue;
          const double cost = spectral_cost(work_.lambda_in, lambda_ + c.delta.col(static_cast<Eigen::Index>(j)));
          if (cost < best || (cost == best && bi >= 0 &&
                              std::tie(c.u, c.v) < std::tie(cands_[bi].u, cands_[bi].v))) {
            best = cost;
            bi = i;
            bj = static_cast<int>(j);
          }
        }
      }
      if (bi < 0) return false;
      Candidate& c = cands_[bi];
      if (mesh_.vertex_alive(c.u) && mesh_.vertex_alive(c.v) &&
          mesh_.check_collapse(c.u, c.v, alphas[bj], options_.legality) == CollapseCheck::Legal) {
        u = c.u;
        v = c.v;
        alpha = alphas[bj];
        return true;
      }
      c.legal[bj] = 0;  // became illegal since it was scored
      c.valid = std::find(c.legal.begin(), c.legal.end(), 1) != c.legal.end();
    }
    return false;
  }

  /// Collapses, updates the Ritz basis exactly (k x k Rayleigh-Ritz) and re-queues the
  /// edges whose cost changed.
  void commit(Index u, Index v, double alpha) {
    const Eigen::Index k = lambda_.size();
    Eigen::MatrixXd A = lambda_.asDiagonal(), B = Eigen::MatrixXd::Identity(k, k);
    for_each_changed_face(u, v, alpha, [&](const auto& x, const auto& r, double sign) {
      const Eigen::Vector3d w = face_weights(x[0], x[1], x[2]);
      const Eigen::VectorXd e0 = r[1] - r[2], e1 = r[2] - r[0], e2 = r[0] - r[1];
      A.noalias() += sign * (w[0] * e0 * e0.transpose() + w[1] * e1 * e1.transpose() +
                             w[2] * e2 * e2.transpose());
      const double third = (x[1] - x[0]).cross(x[2] - x[0]).norm() / 6.0;
      B.noalias() += sign * third * (r[0] * r[0].transpose() + r[1] * r[1].transpose() +
                                     r[2] * r[2].transpose());
    });
    const int su = slot(u), sv = slot(v);
    // Enriched Rayleigh-Ritz on [Q Phi, hat functions of S].
    const bool enrich = options_.local_correction;
    if (enrich) assemble_local(u, v, alpha, local_);
    const Eigen::Index m = enrich ? static_cast<Eigen::Index>(local_.S.size()) : 0;
    Eigen::MatrixXd Af = Eigen::MatrixXd::Zero(k + m, k + m), Bf = Af;
    Af.topLeftCorner(k, k) = A;
    Bf.topLeftCorner(k, k) = B;
    if (enrich) {
      Af.topRightCorner(k, m) = local_.LX.transpose();
      Af.bottomLeftCorner(m, k) = local_.LX;
      Af.bottomRightCorner(m, m) = local_.D;
      const RowMatrix MX = local_.m.asDiagonal() * local_.X;
      Bf.topRightCorner(k, m) = MX.transpose();
      Bf.bottomLeftCorner(m, k) = MX;
      Bf.bottomRightCorner(m, m) = local_.m.asDiagonal();
    }
    rec_neighbors_v_ = mesh_.neighbors(v);
    phi_.row(su) = (1.0 - alpha) * phi_.row(su) + alpha * phi_.row(sv);
    phi_.row(sv).setZero();
    const CollapseRecord rec = mesh_.collapse(u, v, alpha);
    tracker_.apply(rec);
    ++work_.done;
    --work_.alive;
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> rr(
        0.5 * (Af + Af.transpose()), 0.5 * (Bf + Bf.transpose()));
    if (rr.info() == Eigen::Success && rr.eigenvalues().allFinite()) {
      lambda_ = rr.eigenvalues().head(k);
      const Eigen::MatrixXd Y = rr.eigenvectors().leftCols(k);
      RowMatrix next = phi_ * Y.topRows(k);
      for (Eigen::Index i = 0; i < m; ++i) next.row(slot(local_.S[i])) += Y.row(k + i);
      phi_.swap(next);
    } else {
      refresh_at_ = work_.alive + 1;  // basis broke down: refresh right away
    }
    // Drop the edges of v; re-score the edges around the merged vertex and its ring
    // (their faces changed).
    for (Index w : rec_neighbors_v_) {
      auto it = index_.find(key(v, w));
      if (it != index_.end()) cands_[it->second].valid = false;
    }
    std::vector<Index> ring = mesh_.neighbors(u);
    ring.push_back(u);
    std::vector<std::pair<Index, Index>> edges;
    for (Index a : ring) {
      if (!inside(a)) continue;
      for (Index b : mesh_.neighbors(a))
        if (inside(b)) edges.emplace_back(std::min(a, b), std::max(a, b));
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (const auto& [a, b] : edges) score_edge(a, b);
  }

  EditMesh& mesh_;
  ProjectionTracker& tracker_;
  const std::vector<int>& labels_;
  const SimplifyOptions& options_;
  PartitionWork& work_;
  RowMatrix phi_;              ///< Ritz vectors, one row per partition slot
  Eigen::VectorXd lambda_;     ///< current Ritz values
  Index refresh_at_ = 0;
  int since_rescore_ = 0;
  std::vector<Candidate> cands_;
  std::unordered_map<uint64_t, int> index_;
  std::vector<Index> rec_neighbors_v_;
  std::vector<Index> faces_;
  std::vector<Index> local_faces_;
  LocalSystem local_;
};

}  // namespace

void run_fast_partition(EditMesh& mesh, ProjectionTracker& tracker, const std::vector<int>& labels,
                        const SimplifyOptions& options, PartitionWork& work) {
  FastPartition(mesh, tracker, labels, options, work).run();
}

}  // namespace specsimp::detail
