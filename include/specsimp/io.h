#pragma once
/// @file io.h
/// Reading and writing triangle meshes and projection matrices.
///
/// Formats (chosen by file extension, case-insensitive):
///   read:  .obj .off .ply (ASCII and binary) .stl (ASCII and binary)
///   write: .obj .off .ply (ASCII, full double precision: 17 significant digits)
/// Parsing is done by OpenMesh's readers. Polygons are fan-triangulated,
/// unreferenced vertices are dropped (the index map is kept), CRLF line ends are fine.
/// Every failure throws InputError with a one-line message naming the file and problem.

#include <specsimp/mesh.h>

#include <Eigen/SparseCore>
#include <string>
#include <vector>

namespace specsimp {

/// What the reader did to the file's contents to obtain the returned Mesh.
struct ReadInfo {
  Index file_vertices = 0;          ///< vertices in the file
  Index file_faces = 0;             ///< faces (polygons) in the file
  Index triangulated_polygons = 0;  ///< faces with more than three corners, fan-split
  Index dropped_unreferenced = 0;   ///< vertices used by no face, removed
  /// file vertex index -> mesh vertex index, or -1 for a dropped vertex
  std::vector<Index> file_to_mesh;
};

/// Reads a triangle mesh. Throws InputError (unreadable, unknown extension, empty,
/// non-finite coordinates, ...).
Mesh read_mesh(const std::string& path, ReadInfo* info = nullptr);

/// Writes a mesh; the format follows the extension. The file is written to a
/// temporary name beside it and renamed, so a failure never leaves a partial file.
/// Throws InputError when the path cannot be written or the extension is unknown.
/// @param vertex_colors  optional #V by 3 RGB in [0,1] (PLY only; ignored otherwise)
void write_mesh(const std::string& path, const Mesh& mesh,
                const Eigen::MatrixXd* vertex_colors = nullptr);

/// Writes a sparse matrix in Matrix Market coordinate real general format
/// (1-based indices, 17 significant digits), atomically as write_mesh.
void write_matrix_market(const std::string& path, const Eigen::SparseMatrix<double>& A);

/// Reads a Matrix Market coordinate real (general or symmetric) matrix.
Eigen::SparseMatrix<double> read_matrix_market(const std::string& path);

/// Writes `contents` to `path` atomically (temporary file + rename).
void write_file_atomic(const std::string& path, const std::string& contents);

}  // namespace specsimp
