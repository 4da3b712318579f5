// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file repair.h
/// Repairs of a triangle mesh (repair_mesh) and the preparation of an input for
/// simplification (prepare_mesh: the repairs, then the refusal, with a message naming the
/// offending element, of what simplify() cannot take). Included by mesh.h; it needs
/// only the declaration of Mesh, so that the two headers do not include each other.

#include <specsimp/abi.h>

#include <string>
#include <vector>

namespace specsimp {

struct Mesh;        // mesh.h
using Index = int;  ///< vertex / face index (as in mesh.h)

/// What repair_mesh() does with a component that cannot be oriented (a Moebius strip, a
/// Klein bottle). A component is a set of faces joined through edges with two faces.
enum class NonOrientable {
  /// Left as it is: RepairReport::orientable is false and nothing is oriented
  /// (prepare_mesh() refuses the mesh).
  Refuse,
  /// Oriented by a breadth-first walk over its faces from its first face; the edges whose
  /// two faces then disagree (the seam) are cut open: each vertex of the seam gets one
  /// copy (same position) per fan of faces joined across the other edges. The result is
  /// manifold and oriented, with the seam as new boundary.
  Cut,
  /// Its faces are removed (then its vertices, with remove_unreferenced_vertices).
  Drop,
};

/// "refuse", "cut" or "drop" (the Python keyword's values; the --report's "nonorientable").
const char* non_orientable_name(NonOrientable choice);
/// Inverse of non_orientable_name; throws ParameterError for an unknown name.
NonOrientable non_orientable_from_name(const std::string& name);

/// Which repairs repair_mesh() may make. The defaults are the repairs that need no
/// guess: each one keeps the surface the mesh describes.
struct RepairOptions {
  /// Faces that use a vertex twice (no area, no orientation) are removed.
  bool remove_degenerate_faces = true;
  /// Vertices at exactly the same position are merged into the lowest index, except
  /// where merging would make an edge or vertex non-manifold (two surfaces touching
  /// at a point or along a line stay apart).
  bool merge_coincident_vertices = true;
  /// Faces with the same three vertices as an earlier face (in either orientation)
  /// are removed.
  bool remove_duplicate_faces = true;
  /// A vertex where several fans of faces meet, none of its edges having more than two
  /// faces (two surfaces touching at a point, a bowtie), gets one copy per extra fan
  /// (same position): no guess, the surfaces were apart but for the shared index.
  bool split_non_manifold_vertices = true;
  /// Non-manifold edges are split too: an edge with more than two faces keeps two of
  /// them (the first face and the first face oriented against it) and the others are
  /// detached, then every vertex whose faces form several fans gets one copy per extra
  /// fan. Off by default: it chooses which faces stay joined, which a user should ask for.
  bool split_non_manifold = false;
  /// What is done with a component that cannot be oriented; applies when no edge has
  /// more than two faces (otherwise the mesh is left unoriented, orientable false).
  NonOrientable non_orientable = NonOrientable::Refuse;
  /// Faces are flipped to agree with their neighbours (orient_consistently()).
  bool orient = true;
  /// Vertices used by no face are removed (indices are compacted).
  bool remove_unreferenced_vertices = true;
};

/// What repair_mesh() changed.
struct RepairReport {
  Index degenerate_faces = 0;     ///< faces removed because a vertex repeats
  Index merged_vertices = 0;      ///< vertices merged into a coincident one
  Index unmerged_coincident = 0;  ///< coincident vertices kept apart (merging was non-manifold)
  Index duplicate_faces = 0;      ///< faces removed as duplicates
  /// Vertices split into one vertex per fan by split_non_manifold_vertices.
  Index split_fan_vertices = 0;
  Index detached_faces = 0;  ///< faces detached from an edge with more than two faces
  /// Vertex copies added by split_non_manifold (around non-manifold edges).
  Index split_vertices = 0;
  /// Components that cannot be oriented, found (whatever non_orientable did with them).
  Index non_orientable_components = 0;
  /// The first of them, numbered among all components (faces joined through edges with
  /// two faces, in the order of their smallest face), -1 when there is none.
  Index first_non_orientable_component = -1;
  Index first_non_orientable_faces = 0;  ///< its number of faces
  Index first_non_orientable_face = -1;  ///< its smallest face, as an input face index
  Index cut_edges = 0;                   ///< seam edges cut open (NonOrientable::Cut)
  Index cut_vertices = 0;                ///< vertex copies added along the seams
  Index dropped_components = 0;          ///< components removed (NonOrientable::Drop)
  Index dropped_faces = 0;               ///< their faces
  Index flipped_faces = 0;               ///< faces flipped to orient consistently
  Index unreferenced_vertices = 0;       ///< vertices removed because no face uses them
  /// False when the result has a component that cannot be oriented (NonOrientable::Refuse)
  /// or an edge with more than two faces; the orientation is left as it was then.
  bool orientable = true;
  /// Faces of exactly zero area with three distinct vertices. They are kept: removing
  /// one opens a hole and replacing it needs a guess (a new triangulation).
  Index zero_area_faces = 0;
  Index first_zero_area_face = -1;  ///< smallest such face index in the repaired mesh
  /// Input vertex index -> output vertex index (-1: removed). A split or cut vertex maps
  /// to the copy that kept the original index's first fan.
  std::vector<Index> old_to_new;
  /// Output vertex index -> the input vertex it comes from: the lowest index among
  /// merged vertices, for a split or cut copy the vertex it copies (what
  /// renumber_attributes() takes).
  std::vector<Index> new_to_old;
  /// Output face index -> input face index.
  std::vector<Index> face_origin;

  /// True when the mesh was modified.
  bool changed() const;
  /// The changes as one comma-separated phrase ("merged 2 coincident vertices,
  /// removed 1 duplicate face"), or "" when nothing changed.
  std::string summary() const;
};

/// Repairs what RepairOptions asks for, in this order: degenerate faces, coincident
/// vertices, duplicate faces, non-manifold vertices, non-manifold edges, non-orientable
/// components, orientation, unreferenced vertices. Throws InputError when a face index is
/// out of range or a coordinate is not finite (nothing is changed then). On a manifold,
/// orientable mesh the result does not depend on split_non_manifold* and non_orientable.
RepairReport repair_mesh(Mesh& mesh, const RepairOptions& options = {});

/// How prepare_mesh() repairs, and how its messages name what they refuse.
struct PrepareOptions {
  RepairOptions repair;  ///< the repairs (defaults: those that need no guess)
  /// Starts every message ("bunny.obj: ..."); "" for none.
  std::string name = "mesh";
  /// The indices the user knows: source vertex -> mesh vertex (-1: not in the mesh), as
  /// ReadInfo::file_to_mesh; empty when the mesh's own indices are the user's.
  std::vector<Index> source_to_mesh;
  /// Mesh face -> source face, as ReadInfo::face_to_file; empty: the mesh's own.
  std::vector<Index> face_to_source;
  /// Completes the non-manifold message: what the indices are, how to split it.
  std::string index_note = "0-based vertex indices of the mesh";
  /// Where a face index of the non-orientable message counts ("face 17 of the file").
  std::string face_source = "the mesh";
  std::string split_hint = "RepairOptions::split_non_manifold splits it into a manifold mesh";
  /// Completes the non-orientable message ("; " + hint).
  std::string non_orientable_hint =
      "NonOrientable::Cut cuts it open along a seam, NonOrientable::Drop removes it";
  /// Ends the message when every component was dropped as non-orientable.
  std::string all_dropped_hint = "NonOrientable::Cut cuts them open instead";
  /// What was changed before (a reader's triangulation...), continued by the changes.
  std::string earlier_changes;
};

/// What prepare_mesh() did.
struct Preparation {
  RepairReport repair;  ///< repair_mesh()'s report (old_to_new: input -> prepared vertex)
  /// One line for a warning: earlier_changes, the repairs' summary() and the zero-area
  /// faces kept; "" when nothing changed.
  std::string changes;
};

/// Prepares `mesh` for simplify(): repair_mesh() with options.repair, then refuses (throws
/// InputError, one line starting with options.name) what simplify cannot take: a mesh
/// still non-manifold (the first edge or vertex named by its source index), a component
/// that is not orientable (its number, its size and one of its faces by source index,
/// with options.non_orientable_hint), a mesh left without faces (every component dropped)
/// or a vertex with only zero-area faces (no mass). On a refusal `mesh` holds the
/// repaired mesh.
Preparation prepare_mesh(Mesh& mesh, const PrepareOptions& options = {});

}  // namespace specsimp
