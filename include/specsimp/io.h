// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// @file io.h
/// Reading and writing triangle meshes and projection matrices.
///
/// Formats (chosen by file extension, case-insensitive):
///   read:  .obj .off .ply (ASCII and binary) .stl (ASCII and binary)
///   write: .obj .off .ply (ASCII, full double precision: 17 significant digits)
/// Per-vertex attributes (attributes.h) are read by read_mesh_with_attributes() and
/// written by write_mesh(path, mesh, attributes).
/// Every valid layout of these formats reads (PLY: any scalar types, extra scalar and
/// list properties in any order, big and little endian). Each file is parsed once, with
/// exact double coordinates; polygons are fan-triangulated, unreferenced vertices are
/// dropped (the index map is kept), CRLF line ends are fine. Only regular files are read
/// (not devices, FIFOs or sockets), up to 16 GiB; a reader allocates at most a small
/// multiple of the file's size. Every failure throws InputError with a one-line message
/// naming the file and the problem.
///
/// Outputs are written atomically: to a temporary in the target's directory, renamed into
/// place when complete. write_files_atomic extends this to several files: all or none.

#include <specsimp/attributes.h>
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
  /// mesh face index -> file face index (a polygon's triangles share it; STL counts
  /// every facet, the degenerate ones it drops included)
  std::vector<Index> face_to_file;
};

/// Reads a triangle mesh. Throws InputError (unreadable, unknown extension, empty,
/// non-finite coordinates, ...).
Mesh read_mesh(const std::string& path, ReadInfo* info = nullptr);

/// Reads a triangle mesh as read_mesh() does, and its per-vertex attributes, a row per
/// mesh vertex (MeshAttributes::dropped says what is not carried, and why):
///   PLY: every scalar property of the vertex element but x, y, z, of any type; red,
///        green, blue [, alpha] of one type become the attribute "color", nx, ny, nz
///        "normal", u, v (s, t; texture_u, texture_v) "texcoord", the others keep their
///        name. Not carried: a repeated name, a property with a non-finite value (each
///        noted in `dropped`); list properties are not read.
///   OBJ: the vt records as "texcoord" and the vn records as "normal" (Float64), each
///        when every corner of each vertex refers to the same record; when a vertex has
///        two (a seam, flat shading) or some corners none, that attribute is not carried.
///   OFF, STL: none.
/// Also throws InputError for a malformed vt or vn record or a reference out of range
/// (which read_mesh() does not read).
Mesh read_mesh_with_attributes(const std::string& path, MeshAttributes* attributes,
                               ReadInfo* info = nullptr);

/// Writes a mesh; the format follows the extension. The file is written to a
/// temporary name beside it and renamed, so a failure never leaves a partial file.
/// Throws InputError when the path cannot be written or the extension is unknown.
/// @param path           .obj, .off or .ply
/// @param mesh           the mesh written (17 significant digits)
/// @param vertex_colors  optional #V by 3 RGB in [0,1] (PLY only; ignored otherwise)
void write_mesh(const std::string& path, const Mesh& mesh,
                const Eigen::MatrixXd* vertex_colors = nullptr);

/// The contents write_mesh writes (same checks, same exceptions).
std::string mesh_file_contents(const std::string& path, const Mesh& mesh,
                               const Eigen::MatrixXd* vertex_colors = nullptr);

/// Writes a mesh with per-vertex attributes (check_attributes() first: ParameterError),
/// as far as the format holds them: PLY every attribute, a property per column with its
/// column name and storage type, after x, y and z; OBJ the first "texcoord" and the first
/// "normal" (TexCoord and Normal kinds) as vt and vn records, one per vertex, and faces
/// `f v/vt/vn`; OFF none. Without attributes the file is the one write_mesh(path, mesh)
/// writes.
void write_mesh(const std::string& path, const Mesh& mesh, const MeshAttributes& attributes);

/// The contents write_mesh(path, mesh, attributes) writes.
std::string mesh_file_contents(const std::string& path, const Mesh& mesh,
                               const MeshAttributes& attributes);

/// The names of the attributes write_mesh() leaves out for this path's format.
std::vector<std::string> attributes_not_written(const std::string& path,
                                                const MeshAttributes& attributes);

/// True if write_mesh can write this path's extension (.obj, .off, .ply; any case).
bool is_writable_mesh_extension(const std::string& path);

/// Writes a sparse matrix in Matrix Market coordinate real general format
/// (1-based indices, 17 significant digits), atomically as write_mesh.
void write_matrix_market(const std::string& path, const Eigen::SparseMatrix<double>& A);

/// The contents write_matrix_market writes.
std::string matrix_market_contents(const std::string& path, const Eigen::SparseMatrix<double>& A);

/// Reads a Matrix Market coordinate real (general or symmetric) matrix.
Eigen::SparseMatrix<double> read_matrix_market(const std::string& path);

/// Reads a Matrix Market matrix that must be `rows` by `cols`: a file declaring another
/// shape is refused (InputError) at its size line, before anything is allocated.
Eigen::SparseMatrix<double> read_matrix_market(const std::string& path, Index rows, Index cols);

/// Throws InputError unless `path` can be written as an output: its directory exists and
/// is writable, and it is not a directory, a dangling symbolic link or a loop of them, an
/// existing file that is not a regular file (a device, FIFO or socket, directly or through
/// a symbolic link), or a name with a NUL character. Outputs through a symbolic link
/// replace the file it names; the link stays.
void check_output_path(const std::string& path);

/// Writes `contents` to `path` atomically (temporary file + rename). Checks the path as
/// check_output_path does first.
void write_file_atomic(const std::string& path, const std::string& contents);

/// One file for write_files_atomic.
struct FileContents {
  std::string path;
  std::string contents;
};

/// Writes several files all or none: every path is checked (two paths naming one file are
/// refused), every file written to a temporary, and only when all are complete are they
/// renamed into place, each target's previous contents kept beside it (a hard link, or a
/// copy) until the last rename succeeded. When a rename fails (a busy, bind-mounted
/// target), those already made are undone. On failure no target is changed and no
/// temporary is left. What remains: a process killed by SIGKILL (or a power cut) during
/// the renames can leave some new outputs beside old ones, the previous versions kept as
/// ".<name>.specsimp-<pid>-<token>.old" beside them.
void write_files_atomic(const std::vector<FileContents>& files);

}  // namespace specsimp
