// SPDX-License-Identifier: GPL-3.0-or-later
/// @file write_mesh.cpp
/// Mesh writers: OBJ, OFF and ASCII PLY (optional vertex colours), 17 significant digits.
#include "text.h"

#include <specsimp/errors.h>
#include <specsimp/io.h>

#include <cmath>

namespace specsimp {

namespace {

using io_detail::append_double;
using io_detail::append_int;

/// Throws unless the mesh can be written to a file that reads back.
void check_writable_mesh(const std::string& path, const Mesh& mesh) {
  const Index nv = mesh.num_vertices();
  for (Index i = 0; i < nv; ++i)
    if (!mesh.V.row(i).allFinite())
      throw InputError("cannot write " + path + ": vertex " + std::to_string(i) +
                       " has a non-finite coordinate");
  for (Index f = 0; f < mesh.num_faces(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.F(f, k) < 0 || mesh.F(f, k) >= nv)
        throw InputError("cannot write " + path + ": face " + std::to_string(f) +
                         " refers to vertex " + std::to_string(mesh.F(f, k)) +
                         " but the mesh has " + std::to_string(nv) + " vertices");
}

std::size_t size_hint(const Mesh& mesh, std::size_t per_vertex) {
  return static_cast<std::size_t>(mesh.num_vertices()) * per_vertex +
         static_cast<std::size_t>(mesh.num_faces()) * 24 + 256;
}

/// Appends the three coordinates of vertex i, separated by spaces.
void append_point(std::string& out, const Mesh& mesh, Index i) {
  for (int k = 0; k < 3; ++k) {
    if (k) out += ' ';
    append_double(out, mesh.V(i, k));
  }
}

/// Appends "3 a b c\n" lines (0-based), the face records of OFF and PLY.
void append_counted_faces(std::string& out, const Mesh& mesh) {
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    out += '3';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_int(out, mesh.F(f, k));
    }
    out += '\n';
  }
}

std::string obj_text(const Mesh& mesh) {
  std::string out = "# written by specsimp\n";
  out.reserve(size_hint(mesh, 64));
  for (Index i = 0; i < mesh.num_vertices(); ++i) {
    out += "v ";
    append_point(out, mesh, i);
    out += '\n';
  }
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_int(out, static_cast<long long>(mesh.F(f, k)) + 1);
    }
    out += '\n';
  }
  return out;
}

std::string off_text(const Mesh& mesh) {
  std::string out = "OFF\n";
  out.reserve(size_hint(mesh, 64));
  append_int(out, mesh.num_vertices());
  out += ' ';
  append_int(out, mesh.num_faces());
  out += " 0\n";
  for (Index i = 0; i < mesh.num_vertices(); ++i) {
    append_point(out, mesh, i);
    out += '\n';
  }
  append_counted_faces(out, mesh);
  return out;
}

/// [0,1] -> 0..255, NaN -> 0.
int color_byte(double c) {
  if (!(c > 0.0)) return 0;
  if (c >= 1.0) return 255;
  return static_cast<int>(std::lround(c * 255.0));
}

std::string ply_text(const Mesh& mesh, const Eigen::MatrixXd* colors) {
  std::string out = "ply\nformat ascii 1.0\ncomment written by specsimp\nelement vertex ";
  out.reserve(size_hint(mesh, 76));
  append_int(out, mesh.num_vertices());
  out += "\nproperty double x\nproperty double y\nproperty double z\n";
  if (colors) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  out += "element face ";
  append_int(out, mesh.num_faces());
  out += "\nproperty list uchar int vertex_indices\nend_header\n";
  for (Index i = 0; i < mesh.num_vertices(); ++i) {
    append_point(out, mesh, i);
    if (colors)
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_int(out, color_byte((*colors)(i, k)));
      }
    out += '\n';
  }
  append_counted_faces(out, mesh);
  return out;
}

}  // namespace

bool is_writable_mesh_extension(const std::string& path) {
  const std::string e = io_detail::to_lower(io_detail::extension_of(path));
  return e == ".obj" || e == ".off" || e == ".ply";
}

std::string mesh_file_contents(const std::string& path, const Mesh& mesh,
                               const Eigen::MatrixXd* vertex_colors) {
  const std::string ext = io_detail::extension_of(path);
  if (!is_writable_mesh_extension(path))
    throw InputError("cannot write " + path + ": unknown mesh format '" + ext +
                     "' (expected .obj, .off or .ply)");
  check_writable_mesh(path, mesh);
  const std::string e = io_detail::to_lower(ext);
  if (vertex_colors && e == ".ply" &&
      (vertex_colors->rows() != mesh.V.rows() || vertex_colors->cols() != 3))
    throw ParameterError("cannot write " + path + ": vertex colors are " +
                         std::to_string(vertex_colors->rows()) + " by " +
                         std::to_string(vertex_colors->cols()) + ", expected " +
                         std::to_string(mesh.V.rows()) + " by 3");
  if (e == ".obj") return obj_text(mesh);
  if (e == ".off") return off_text(mesh);
  return ply_text(mesh, vertex_colors);
}

void write_mesh(const std::string& path, const Mesh& mesh, const Eigen::MatrixXd* vertex_colors) {
  write_file_atomic(path, mesh_file_contents(path, mesh, vertex_colors));
}

}  // namespace specsimp
