// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Private to the fast engine (fast_piece.cpp): the star of an edge (u, v), the faces
// around u and v, as the estimators (estimator.h) see it: per-face terms, the local
// system of the merged vertex and the per-thread work space.
#include <specsimp/edit_mesh.h>
#include <specsimp/operators.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <utility>
#include <vector>

#include "../piece_work.h"

namespace specsimp::detail {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstRow = Eigen::Map<const Eigen::ArrayXd>;

/// Cotangent weights w (w[c] for the edge opposite corner c) and a third of the area
/// of a triangle, from one cross product (the three corners share |n| = 2 area): the
/// same rule as face_cotangents() (a face with no area, or a cotangent beyond
/// kMaxCotangent, adds nothing) in a third of its arithmetic, which the engine runs for
/// every face of every star it estimates. (Not face_cotangents() itself: its per-corner
/// cross products round differently, and the outputs would change.)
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

/// A vertex with more alive faces than this has a high valence. Every collapse next
/// to one changes the star of all its edges, and an edge's estimate sums over its
/// star, so the eager scheme costs O(valence^2) per collapse (a 5,000-valence fan
/// disk: hours). At such a vertex instead:
///  - its edges are re-estimated when they reach the top of the queue with a star
///    changed by more than an eighth of its faces (a stamp per vertex), not after every
///    collapse nearby;
///  - only the placement leaving it in place is tried, whose estimate sums over the
///    faces of the other end alone (changed_end());
///  - no local correction (its dense system would have the size of the ring), and it
///    stays out of the neighbours' local systems.
/// Ordinary meshes stay below it, and their results do not change (sphere.obj -> 200
/// reaches valence 37).
constexpr int kHighValence = 64;

/// More than kHighValence alive faces at v (counts at most that many).
inline bool high_valence(const EditMesh& mesh, Index v) {
  int faces = 0;
  for (Index f : mesh.star(v))
    if (mesh.face_alive(f) && ++faces > kHighValence) return true;
  return false;
}

/// Either end of (u, v) has a high valence.
inline bool high_valence_edge(const EditMesh& mesh, Index u, Index v) {
  return high_valence(mesh, u) || high_valence(mesh, v);
}

/// One piece as the fast engine's parts see it: which vertices and faces are inside,
/// and each vertex's slot (its index in work.vertices, the row of its Ritz vector).
struct PieceView {
  const EditMesh& mesh;
  const std::vector<int>& labels;
  const PieceWork& work;

  bool inside(Index v) const { return labels[v] == work.id; }
  bool inside_face(Index f) const {
    const auto& t = mesh.face(f);
    return inside(t[0]) && inside(t[1]) && inside(t[2]);
  }
  int slot(Index v) const {
    if (work.slot_of) return (*work.slot_of)[v];
    return static_cast<int>(std::lower_bound(work.vertices.begin(), work.vertices.end(), v) -
                            work.vertices.begin());
  }
  size_t slots() const { return work.vertices.size(); }
};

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
  std::vector<Index> S;  ///< kernel ids (the merged vertex is u)
  RowMatrix X;           ///< |S| x k rows of Q Phi
  RowMatrix LX;          ///< |S| x k rows of L' Q Phi
  Eigen::MatrixXd D;     ///< |S| x |S| block of L'
  Eigen::VectorXd m;     ///< |S| lumped masses in M'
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
  /// The merged vertex's position of the placement being estimated when it is not on
  /// the edge (an optimal placement); null: EditMesh::merged_position().
  const Eigen::Vector3d* at = nullptr;
  /// Cached topology of the last (u, v) (valid until the mesh changes).
  Index topo_u = -1, topo_v = -1;
  bool topo_valid = false;
  std::vector<Index> faces, local_faces;
  std::vector<LocalTriangle> tris;  ///< the triangles at the merged vertex
  LocalSystem base;  ///< the alpha-independent part of the local system of (topo_u, topo_v)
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
  bool partial = false;      ///< only the faces a placement changes (StarEstimator::changed_end)
  std::vector<Index> verts;  ///< by local id
  std::vector<const double*> rows;       ///< Ritz rows by local id (into the ritz() cache)
  std::vector<std::pair<int, int>> rim;  ///< edges of the kept faces away from u and v
  SlotMap star_id;                       ///< local id of a star vertex, by slot
  std::vector<int> rim_head, rim_next;   ///< rim edges by their lower local id (lists)
  SlotMap in_S;                          ///< index in the local system's S, by slot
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
  Eigen::VectorXd sorted;              ///< a sorted estimate (placement margin)
  std::vector<FirstOrder> placements;  ///< per placement
  std::vector<double> placement_cost;  ///< screened marginal cost per placement
  // correct(): C = (L' - l M') X on S, W = L'_SS^-1 C; the pencil (L'_SS, M'_SS) as the
  // eigenpairs of M^-1/2 L'_SS M^-1/2 (root_inv = M^-1/2) and Y = Q^T M^-1/2 C.
  Eigen::MatrixXd C, W, Y;
  Eigen::LDLT<Eigen::MatrixXd> ldlt0;
  Eigen::VectorXd root_inv;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> pencil;
};

}  // namespace specsimp::detail
