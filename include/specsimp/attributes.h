// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file attributes.h
/// Per-vertex attributes (colours, normals, texture coordinates, any scalar property) and
/// how they follow a mesh: through the repairs' renumbering (renumber_attributes) and
/// through a projection P (transfer_attributes: attribute_out = P * attribute_in, then
/// each kind's rule). read_mesh_with_attributes() and write_mesh() (io.h) read and write
/// them.

#include <specsimp/abi.h>
#include <specsimp/mesh.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <string>
#include <vector>

namespace specsimp {

/// What an attribute means, which decides its rule after a projection.
enum class AttributeKind {
  Color,     ///< red, green, blue [, alpha]: clamped to [0, 1] (float) or the type's range
  Normal,    ///< nx, ny, nz: renormalised to unit length (a zero vector stays zero)
  TexCoord,  ///< texture coordinates (u, v [, w]): interpolated as they are
  Scalar,    ///< any other property: interpolated; integer types rounded and clamped
};

/// The storage type of an attribute's values, as in a PLY file (OBJ's are Float64).
enum class ScalarType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

/// The value of `type` nearest `value`: the nearest integer clamped to the type's range
/// for the integer types, the nearest float for Float32, `value` for Float64.
double to_storage(ScalarType type, double value);

/// The PLY name of a type: "char", "uchar", "short", "ushort", "int", "uint", "float",
/// "double".
const char* scalar_type_name(ScalarType type);

/// One attribute: a value row per vertex.
struct VertexAttribute {
  /// Unique among a mesh's attributes: "color", "normal", "texcoord" for the grouped kinds,
  /// the property's name for a Scalar.
  std::string name;
  AttributeKind kind = AttributeKind::Scalar;
  ScalarType type = ScalarType::Float64;  ///< every column's storage type
  /// The file's name of each column (PLY: "red", "green", "blue"; "nx", "ny", "nz"; the
  /// property's name); empty: the conventional names (column_names()).
  std::vector<std::string> columns;
  /// #V by #columns values, each representable in `type` (integers for an integer type).
  Eigen::MatrixXd values;
};

/// A mesh's per-vertex attributes, in file order.
struct MeshAttributes {
  std::vector<VertexAttribute> vertex;
  /// What the file had that is not carried, one phrase each ("texture coordinates: not one
  /// per vertex (vertex 3 has 2, a seam)"): for a warning line.
  std::vector<std::string> dropped;

  bool empty() const { return vertex.empty(); }
  /// The attribute named `name`, or nullptr.
  const VertexAttribute* find(const std::string& name) const;
};

/// The column names of `a`: a.columns when given, else red green blue alpha (Color),
/// nx ny nz (Normal), s t r (TexCoord), the name (one Scalar column) or name_0, name_1, ...
std::vector<std::string> column_names(const VertexAttribute& a);

/// Throws ParameterError unless every attribute has `vertices` rows, at least one column
/// (at most 4 for a Color, 3 for a Normal or TexCoord), finite values, a unique non-empty
/// name and as many column names as columns when it gives them.
void check_attributes(const MeshAttributes& attributes, Index vertices);

/// The attributes of renumbered vertices: row j of the result is row source[j] of
/// `attributes` (RepairReport::new_to_old: a merged vertex keeps the values of the lowest
/// index among those merged, a split copy those of the vertex it copies). `dropped` is kept.
/// Throws ParameterError when an index is out of range.
MeshAttributes renumber_attributes(const MeshAttributes& attributes,
                                   const std::vector<Index>& source);

/// The attributes carried through a projection: values_out = P * values_in (P #out by #in,
/// rows summing to 1, each output vertex a convex combination of input vertices), then per
/// kind: normals renormalised to unit length, colours clamped to [0, 1] (float types) or
/// to the type's range, and every value rounded to its storage type (nearest integer,
/// clamped to the type's range, for the integer types; nearest float for Float32).
/// `dropped` is kept. Throws ParameterError unless P has a column per attribute row.
MeshAttributes transfer_attributes(const MeshAttributes& attributes,
                                   const Eigen::SparseMatrix<double>& P);

}  // namespace specsimp
