// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file mesh.h
/// The plain triangle mesh (vertex and face matrices) and its topology queries. The
/// repairs (repair_mesh, prepare_mesh) are declared in repair.h, which this header
/// includes.

#include <specsimp/abi.h>
#include <specsimp/repair.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace specsimp {

using Index = int;  ///< vertex / face index
using MatrixX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatrixX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// An indexed triangle mesh.
/// @param V  #V by 3 vertex positions
/// @param F  #F by 3 vertex indices per triangle, counter-clockwise seen from outside
struct Mesh {
  MatrixX3d V;
  MatrixX3i F;

  Index num_vertices() const { return static_cast<Index>(V.rows()); }
  Index num_faces() const { return static_cast<Index>(F.rows()); }
};

/// Topological and metric summary of a mesh (what `specsimp info` prints).
struct MeshStats {
  Index vertices = 0;
  Index faces = 0;
  Index edges = 0;
  Index components = 0;       ///< connected components (by shared vertices)
  Index boundary_loops = 0;   ///< closed loops of boundary edges
  Index boundary_edges = 0;
  Index non_manifold_edges = 0;     ///< edges with more than two faces
  Index non_manifold_vertices = 0;  ///< vertices whose one-ring is not a single fan
  Index unreferenced_vertices = 0;
  /// Smallest-index offenders, for error messages (-1 when there is none).
  Index first_non_manifold_edge[2] = {-1, -1};
  Index first_non_manifold_vertex = -1;
  bool manifold = true;             ///< no non-manifold edge or vertex
  bool oriented = true;             ///< every interior edge used once in each direction
  int euler_characteristic = 0;     ///< V - E + F over referenced vertices
  /// Every component can be oriented (checked on manifold meshes; false otherwise).
  bool orientable = true;
  /// Sum over components of (2 - chi_c - b_c) / 2; meaningful only when genus_defined.
  int genus = 0;
  /// The genus is defined: the mesh is manifold and orientable (a Klein bottle has none).
  bool genus_defined = true;
  double area = 0.0;
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();
};

/// Computes every field of MeshStats. Works on non-manifold meshes too; throws
/// InputError for a face index out of range.
MeshStats mesh_stats(const Mesh& mesh);

/// Number of connected components (vertices joined by faces; isolated vertices count).
Index count_components(const Mesh& mesh);

/// Component id per vertex, in 0..components-1.
std::vector<Index> component_labels(const Mesh& mesh, Index* num_components = nullptr);

/// Number of boundary loops (edges used by exactly one face, chained).
Index count_boundary_loops(const Mesh& mesh);

/// Total surface area.
double surface_area(const Mesh& mesh);

/// Area of face f.
double face_area(const Mesh& mesh, Index f);

/// A vertex so far from the rest of the mesh that the geometry around it cannot be
/// computed in double precision: an endpoint of an edge longer than
/// kFarOutlierEdgeRatio times the median edge length (the endpoint farther from the
/// per-axis median of the vertices). -1 when there is none. `ratio`, if given, receives
/// the longest edge over the median edge length.
Index far_outlier_vertex(const Mesh& mesh, double* ratio = nullptr);
inline constexpr double kFarOutlierEdgeRatio = 1e12;

/// Throws InputError naming the vertex far_outlier_vertex() finds, if any: by its index in
/// the file when `file_to_mesh` (ReadInfo::file_to_mesh) is given, else in the mesh.
void check_far_outlier(const Mesh& mesh, const std::vector<Index>& file_to_mesh = {});

/// Makes the orientation of every connected component consistent: faces are flipped
/// to agree with the first face of their component, reached through shared edges.
/// Returns the number of flipped faces, or -1 when a component is not orientable (a
/// Moebius strip) or an edge has more than two faces; the mesh is unchanged then.
/// Throws InputError for a face index out of range.
Index orient_consistently(Mesh& mesh);

/// One line naming the non-manifold elements counted in `stats` and the first edge or
/// vertex ("" for a manifold mesh), for error messages.
std::string describe_non_manifold(const MeshStats& stats);

/// The exponent e for which 2^e times the mesh's largest bounding-box extent lies in
/// [1, 2) (the largest coordinate magnitude when every vertex coincides; 0 for a mesh
/// without vertices or with a non-finite coordinate). Multiplying coordinates by a power of
/// two is exact, so the library computes at such a scale (working_scale_exponent()) and
/// scales its results back: lengths of 1e-300 to 1e300 are computed with (products of four
/// coordinates, as in squared areas, stay in range).
int scale_exponent(const Mesh& mesh);

/// Multiplies every coordinate by 2^e (exact while the results stay normal numbers).
void scale_by_power_of_two(Mesh& mesh, int e);

/// The exponent simplify() and prepare_mesh() scale a mesh by before they compute:
/// scale_exponent() when the mesh's largest extent lies outside [2^-20, 2^20], else 0.
/// Inside that range nothing under- or overflows; the fast engine on partitioned meshes
/// is not exactly invariant under scaling, and leaving such meshes at their own scale
/// keeps its outputs what they were.
int working_scale_exponent(const Mesh& mesh);
inline constexpr int kWorkingScaleWindow = 20;

/// Scales the mesh about its area-weighted centroid so its surface area is 1.
/// Returns the scale factor applied. Throws InputError for zero area.
double normalize_unit_area(Mesh& mesh);

}  // namespace specsimp
