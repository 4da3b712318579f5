// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file edit_mesh.h
/// The mesh kernel for simplification: a triangle mesh that supports edge collapse,
/// its exact undo (vertex split) and the legality predicates of thesis §3.1.5, and the
/// projection P that its collapses build (ProjectionTracker).
///
/// Storage: positions, faces and per-vertex incident-face lists, with "alive" flags.
/// Nothing is compacted and no shared counter is touched while collapsing, so
/// collapses whose closed one-rings share no vertex (e.g. in non-neighbouring
/// partitions, §3.1.4) may run concurrently without locks. A collapse (u <- v) only
/// writes: u's position and face list, v's alive flag, and the faces incident to u or v.
/// Incident-face lists of other vertices may keep references to dead faces; every
/// reader skips them.

#include <specsimp/input_surface.h>
#include <specsimp/mesh.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace specsimp {

/// Everything a collapse changed, enough to undo it and to build its restriction
/// matrix Q (Eqs. 4.2-4.5): row u' of Q is (1-alpha) e_u + alpha e_v.
struct CollapseRecord {
  Index u = -1;          ///< surviving vertex (takes the merged position)
  Index v = -1;          ///< removed vertex
  double alpha = 0.5;    ///< merged position u' = (1-alpha) u + alpha v (Eq. 4.4)
  Eigen::Vector3d old_u = Eigen::Vector3d::Zero();  ///< u's position before
  std::vector<Index> removed_faces;  ///< faces that contained both u and v
  std::vector<Index> moved_faces;    ///< faces in which v was replaced by u
  std::vector<Index> old_star_u;     ///< u's incident-face list before
};

/// Thresholds of the legality checks. Rule 2 of §3.1.5, the link condition, is not an
/// option: it is always checked, since a collapse that fails it makes the mesh
/// non-manifold.
struct LegalityOptions {
  bool check_boundary = true;   ///< §3.1.5 rule 1
  bool check_normals = true;    ///< §3.1.5 rule 3: no normal flip, no degenerate triangle
  bool check_dihedral = true;   ///< §3.1.5 rule 4
  /// Largest allowed angle (degrees) between the normals of two triangles sharing an
  /// edge at the merged vertex, unless the collapse does not make it worse.
  double max_dihedral_degrees = 150.0;
  /// Rule 5: every triangle the collapse moves must face the same way as the input
  /// surface where it lies: the cosine between its normal and the input's interpolated
  /// vertex normal at the closest input point of its centroid (InputSurface::facing,
  /// the measure of bench/check_output) must exceed min_surface_cosine.
  bool check_input_surface = true;
  /// Rule 5 threshold; slightly above 0 so that rounding cannot let a fold through.
  double min_surface_cosine = 1e-3;
};

/// Outcome of check_collapse: the first rule the collapse breaks, or Legal.
enum class CollapseCheck {
  Legal,
  NotAnEdge,       ///< u, v not adjacent, dead, or equal
  Boundary,        ///< both ends on the boundary but the edge is interior
  Link,            ///< link condition fails (or the result would degenerate)
  NormalFlip,      ///< a remaining triangle would flip or become degenerate
  Dihedral,        ///< a too sharp fold would appear at the merged vertex
  SurfaceFold,     ///< a moved triangle would face against the input surface
  Locked,          ///< it would remove or move a locked vertex (EditMesh::set_locked)
};

/// Human-readable name of a CollapseCheck value.
const char* to_string(CollapseCheck check);

/// Triangle mesh with edge collapse and undo.
class EditMesh {
 public:
  /// Builds the kernel from a manifold triangle mesh (faces with three distinct
  /// valid indices), and the query structure over it that rule 5 measures against.
  /// Throws InputError otherwise.
  explicit EditMesh(const Mesh& mesh);

  /// The mesh the kernel was built from, as a query structure (shared by copies: it
  /// never changes; collapses and undo do not touch it).
  const InputSurface& input_surface() const { return *input_surface_; }

  // ---- sizes and element access ------------------------------------------------
  Index vertex_capacity() const { return static_cast<Index>(pos_.size()); }
  Index face_capacity() const { return static_cast<Index>(faces_.size()); }
  bool vertex_alive(Index v) const { return vertex_alive_[v] != 0; }
  bool face_alive(Index f) const { return face_alive_[f] != 0; }
  const Eigen::Vector3d& position(Index v) const { return pos_[v]; }
  const std::array<Index, 3>& face(Index f) const { return faces_[f]; }
  /// Incident faces of v; may contain dead faces (skip them with face_alive()).
  const std::vector<Index>& star(Index v) const { return star_[v]; }
  /// O(#vertices) scan: alive vertices / faces.
  Index count_alive_vertices() const;
  Index count_alive_faces() const;

  // ---- local queries -----------------------------------------------------------
  /// Alive neighbours of v (each once).
  std::vector<Index> neighbors(Index v) const;
  /// The same into `out` (cleared first), which keeps its capacity between calls.
  void neighbors(Index v, std::vector<Index>& out) const;
  /// Number of alive faces containing both u and v (0: not an edge).
  int edge_face_count(Index u, Index v) const;
  bool is_edge(Index u, Index v) const { return edge_face_count(u, v) > 0; }
  bool is_boundary_edge(Index u, Index v) const { return edge_face_count(u, v) == 1; }
  bool is_boundary_vertex(Index v) const;

  // ---- locked vertices (landmarks the simplification keeps) -------------------------
  /// Locks v: no collapse may remove it (v of collapse()) or move it (u with alpha != 0);
  /// check_topology() and check_placement() refuse such collapses (CollapseCheck::Locked).
  void set_locked(Index v);
  /// Whether v is locked (none is until set_locked()).
  bool locked(Index v) const { return !locked_.empty() && locked_[v] != 0; }
  /// Whether collapsing v into u at alpha leaves every locked vertex where it is: v is
  /// not locked, and u is not or alpha is 0.
  bool locks_allow(Index u, Index v, double alpha) const {
    return !locked(v) && (alpha == 0.0 || !locked(u));
  }
  /// Turns the collapse (v into u at alpha) of edge (u, v) into the one the locks allow:
  /// unchanged when neither end is locked; the locked end surviving in place (alpha 0)
  /// when one is. Returns false (nothing changed) when both are: no collapse of the edge
  /// is allowed.
  bool orient_for_locks(Index& u, Index& v, double& alpha) const;

  // ---- legality predicates (§3.1.5), each separate -----------------------------
  /// Rule 1: if both u and v are boundary vertices, (u,v) must be a boundary edge.
  bool boundary_rule_ok(Index u, Index v) const;
  /// Rule 2: every common neighbour of u and v lies in a face with (u,v); also refuses
  /// collapses that would leave a degenerate (valence < 3 interior) vertex or would
  /// remove the last triangles of a component.
  bool link_condition_ok(Index u, Index v) const;
  /// Rule 3: no remaining triangle around u or v flips its normal or becomes
  /// degenerate when u and v move to `p`; nor does it turn more than 90 degrees from
  /// its own normal in the mesh the kernel was built from (many small turns would
  /// otherwise fold the surface over).
  bool normals_ok(Index u, Index v, const Eigen::Vector3d& p) const;
  /// Rule 4: after moving to `p`, the largest angle between normals of adjacent
  /// triangles at the merged vertex is at most the threshold, or no larger than before.
  bool dihedral_ok(Index u, Index v, const Eigen::Vector3d& p, double max_degrees) const;
  /// Rule 5: after moving to `p`, every triangle around u or v that moves faces the
  /// input surface (the mesh the kernel was built from) with a cosine above
  /// `min_cosine` (InputSurface::facing). Triangles that do not move are not checked.
  bool surface_ok(Index u, Index v, const Eigen::Vector3d& p, double min_cosine) const;
  /// Runs the enabled predicates in the order above.
  CollapseCheck check_collapse(Index u, Index v, double alpha,
                               const LegalityOptions& options = {}) const;
  /// check_collapse() with the merged vertex at `at` instead of merged_position() (alpha
  /// still decides what the locks allow).
  CollapseCheck check_collapse_at(Index u, Index v, double alpha, const Eigen::Vector3d& at,
                                  const LegalityOptions& options = {}) const;
  /// The part of check_collapse that does not depend on the placement (is an edge, v not
  /// locked, rules 1 and 2), for callers trying several placements of one edge.
  CollapseCheck check_topology(Index u, Index v, const LegalityOptions& options = {}) const;
  /// The rest (a locked u stays in place, rules 3-5 at the placement alpha);
  /// check_topology must have passed.
  CollapseCheck check_placement(Index u, Index v, double alpha,
                                const LegalityOptions& options = {}) const;
  /// check_placement() with the merged vertex at `at` instead of merged_position()
  /// (alpha still decides what the locks allow).
  CollapseCheck check_placement_at(Index u, Index v, double alpha, const Eigen::Vector3d& at,
                                   const LegalityOptions& options = {}) const;

  /// Merged position (Eq. 4.4).
  Eigen::Vector3d merged_position(Index u, Index v, double alpha) const {
    return (1.0 - alpha) * pos_[u] + alpha * pos_[v];
  }

  // ---- mutation ----------------------------------------------------------------
  /// Collapses v into u (u survives at (1-alpha) u + alpha v; a locked u keeps its
  /// position bit for bit, signed zeros included). The caller must have checked
  /// legality; only "u, v form an edge" and the locks are asserted.
  CollapseRecord collapse(Index u, Index v, double alpha = 0.5);
  /// collapse() with the merged vertex at `at` (the record's alpha is `alpha`, which a
  /// projection and the Ritz rows interpolate with).
  CollapseRecord collapse_at(Index u, Index v, double alpha, const Eigen::Vector3d& at);
  /// Checks, then collapses; std::nullopt (and *why, if given) when illegal.
  std::optional<CollapseRecord> try_collapse(Index u, Index v, double alpha = 0.5,
                                             const LegalityOptions& options = {},
                                             CollapseCheck* why = nullptr);
  /// Vertex split: exactly undoes `record`, which must be the most recent collapse
  /// not yet undone in the region it touched.
  void undo(const CollapseRecord& record);

  /// Moves a vertex (used by placement optimisation). No checks.
  void set_position(Index v, const Eigen::Vector3d& p) { pos_[v] = p; }

  // ---- whole-mesh ----------------------------------------------------------------
  /// Checks every connectivity invariant: alive faces have three distinct alive
  /// vertices and are listed in their vertices' stars; stars list only faces holding
  /// the vertex; every edge has one or two faces, two with opposite orientation;
  /// every alive vertex has a face and a single fan; no duplicate faces; positions
  /// finite. Returns true when valid, else false with the first violation in *why.
  bool validate(std::string* why = nullptr) const;

  /// Compacts alive vertices and faces into a Mesh.
  /// @param[out] old_to_new  vertex_capacity() entries: new index or -1 when dead
  Mesh to_mesh(std::vector<Index>* old_to_new = nullptr) const;

 private:
  void faces_around(Index v, std::vector<Index>& out) const;

  std::vector<Eigen::Vector3d> pos_;
  std::vector<std::array<Index, 3>> faces_;
  std::vector<std::vector<Index>> star_;
  std::vector<char> vertex_alive_;
  std::vector<char> face_alive_;
  std::vector<Eigen::Vector3d> reference_normal_;  ///< unit normal at construction (0: degenerate)
  std::vector<char> locked_;                       ///< per vertex (empty: none locked)
  std::shared_ptr<const InputSurface> input_surface_;
};

/// Tracks P = Q_n ... Q_1 (Eq. 4.5) through a sequence of collapses.
/// Stored as one sparse row per (fine-indexed) vertex: a collapse (u <- v, alpha) sets
/// row_u = (1-alpha) row_u + alpha row_v (Eq. 4.3 for alpha = 1/2) and drops row_v.
/// Rows of different vertices are independent, so collapses in separate regions may be
/// applied concurrently.
class ProjectionTracker {
 public:
  explicit ProjectionTracker(Index num_fine_vertices);

  /// Applies the restriction Q of one collapse.
  void apply(const CollapseRecord& record);

  /// Current row of vertex v as (fine index, weight) pairs, sorted by index.
  const std::vector<std::pair<Index, double>>& row(Index v) const { return rows_[v]; }

  /// Assembles P for the compacted coarse mesh.
  /// @param old_to_new  from EditMesh::to_mesh: kernel vertex -> coarse vertex or -1
  /// @return #coarse by #fine sparse matrix, rows summing to 1
  Eigen::SparseMatrix<double> matrix(const std::vector<Index>& old_to_new) const;

  /// Starts (or restarts) a segment: from now on the collapses are also tracked from
  /// the vertices alive now, for segment_matrix(), the P between two snapshots of one
  /// run (a hierarchy's consecutive levels).
  void start_segment();
  /// P of the collapses applied since start_segment(): #coarse by #(vertices alive at
  /// its start), rows summing to 1.
  /// @param old_to_new    kernel vertex -> coarse vertex or -1, now
  /// @param start_to_new  kernel vertex -> vertex of the snapshot taken at the
  ///                      segment's start or -1 (EditMesh::to_mesh's maps)
  Eigen::SparseMatrix<double> segment_matrix(const std::vector<Index>& old_to_new,
                                             const std::vector<Index>& start_to_new) const;

 private:
  using Row = std::vector<std::pair<Index, double>>;
  std::vector<Row> rows_;
  std::vector<Row> segment_rows_;  ///< by kernel vertex of the segment's start (empty: none)
};

}  // namespace specsimp
