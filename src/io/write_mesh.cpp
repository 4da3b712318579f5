// SPDX-License-Identifier: GPL-3.0-or-later
/// @file write_mesh.cpp
/// Mesh writers: OBJ, OFF and ASCII PLY with the per-vertex attributes each holds, 17
/// significant digits.
#include "text.h"

#include <specsimp/errors.h>
#include <specsimp/io.h>

#include <algorithm>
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

/// The attributes written to a file of extension `e` (lower case): PLY every one, OBJ the
/// first TexCoord and the first Normal, OFF none.
std::vector<const VertexAttribute*> held_attributes(const std::string& e,
                                                    const MeshAttributes& attributes) {
  std::vector<const VertexAttribute*> held;
  bool texcoord = false, normal = false;
  for (const VertexAttribute& a : attributes.vertex) {
    if (e == ".ply") {
      held.push_back(&a);
    } else if (e == ".obj" && a.kind == AttributeKind::TexCoord && !texcoord) {
      held.push_back(&a);
      texcoord = true;
    } else if (e == ".obj" && a.kind == AttributeKind::Normal && !normal) {
      held.push_back(&a);
      normal = true;
    }
  }
  return held;
}

/// Appends a value in its storage type: an integer, a float's shortest text, 17 digits.
void append_value(std::string& out, ScalarType type, double v) {
  if (type == ScalarType::Float64)
    append_double(out, v);
  else if (type == ScalarType::Float32)
    io_detail::append_float(out, static_cast<float>(v));
  else
    append_int(out, std::llround(v));
}

/// Appends " a b c": row i of every attribute in `attributes`.
void append_attribute_row(std::string& out, const std::vector<const VertexAttribute*>& attributes,
                          Index i) {
  for (const VertexAttribute* a : attributes)
    for (Eigen::Index c = 0; c < a->values.cols(); ++c) {
      out += ' ';
      append_value(out, a->type, a->values(i, c));
    }
}

std::string obj_text(const Mesh& mesh, const std::vector<const VertexAttribute*>& attributes) {
  std::string out = "# written by specsimp\n";
  out.reserve(size_hint(mesh, 64 * (1 + attributes.size())));
  const VertexAttribute *texcoord = nullptr, *normal = nullptr;
  for (const VertexAttribute* a : attributes)
    (a->kind == AttributeKind::TexCoord ? texcoord : normal) = a;
  for (Index i = 0; i < mesh.num_vertices(); ++i) {
    out += "v ";
    append_point(out, mesh, i);
    out += '\n';
  }
  for (const auto& [record, a] : {std::pair{"vt", texcoord}, {"vn", normal}})
    if (a)
      for (Index i = 0; i < mesh.num_vertices(); ++i) {
        out += record;
        append_attribute_row(out, {a}, i);
        out += '\n';
      }
  // The corners: v, v/vt, v//vn or v/vt/vn, the same index in each.
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      const long long v = static_cast<long long>(mesh.F(f, k)) + 1;
      append_int(out, v);
      if (texcoord) {
        out += '/';
        append_int(out, v);
      }
      if (normal) {
        out += texcoord ? "/" : "//";
        append_int(out, v);
      }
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

std::string ply_text(const Mesh& mesh, const std::vector<const VertexAttribute*>& attributes) {
  std::string out = "ply\nformat ascii 1.0\ncomment written by specsimp\nelement vertex ";
  out.reserve(size_hint(mesh, 76 + 20 * attributes.size()));
  append_int(out, mesh.num_vertices());
  out += "\nproperty double x\nproperty double y\nproperty double z\n";
  for (const VertexAttribute* a : attributes)
    for (const std::string& name : column_names(*a))
      out += std::string("property ") + scalar_type_name(a->type) + " " + name + "\n";
  out += "element face ";
  append_int(out, mesh.num_faces());
  out += "\nproperty list uchar int vertex_indices\nend_header\n";
  for (Index i = 0; i < mesh.num_vertices(); ++i) {
    append_point(out, mesh, i);
    append_attribute_row(out, attributes, i);
    out += '\n';
  }
  append_counted_faces(out, mesh);
  return out;
}

/// Throws unless the path has a writable extension; returns it in lower case.
std::string writable_extension(const std::string& path) {
  const std::string ext = io_detail::extension_of(path);
  if (!is_writable_mesh_extension(path))
    throw InputError("cannot write " + path + ": unknown mesh format '" + ext +
                     "' (expected .obj, .off or .ply)");
  return io_detail::to_lower(ext);
}

/// The file's text: OBJ, OFF or PLY by `e`, with the attributes it holds.
std::string mesh_text(const std::string& e, const Mesh& mesh, const MeshAttributes& attributes) {
  const std::vector<const VertexAttribute*> held = held_attributes(e, attributes);
  if (e == ".obj") return obj_text(mesh, held);
  if (e == ".off") return off_text(mesh);
  return ply_text(mesh, held);
}

}  // namespace

bool is_writable_mesh_extension(const std::string& path) {
  const std::string e = io_detail::to_lower(io_detail::extension_of(path));
  return e == ".obj" || e == ".off" || e == ".ply";
}

std::string mesh_file_contents(const std::string& path, const Mesh& mesh,
                               const Eigen::MatrixXd* vertex_colors) {
  const std::string e = writable_extension(path);
  check_writable_mesh(path, mesh);
  MeshAttributes attributes;
  if (vertex_colors && e == ".ply") {
    if (vertex_colors->rows() != mesh.V.rows() || vertex_colors->cols() != 3)
      throw ParameterError("cannot write " + path + ": vertex colors are " +
                           std::to_string(vertex_colors->rows()) + " by " +
                           std::to_string(vertex_colors->cols()) + ", expected " +
                           std::to_string(mesh.V.rows()) + " by 3");
    VertexAttribute color;
    color.name = "color";
    color.kind = AttributeKind::Color;
    color.type = ScalarType::UInt8;
    color.values =
        vertex_colors->unaryExpr([](double c) { return static_cast<double>(color_byte(c)); });
    attributes.vertex.push_back(std::move(color));
  }
  return mesh_text(e, mesh, attributes);
}

std::string mesh_file_contents(const std::string& path, const Mesh& mesh,
                               const MeshAttributes& attributes) {
  const std::string e = writable_extension(path);
  check_writable_mesh(path, mesh);
  try {
    check_attributes(attributes, mesh.num_vertices());
  } catch (const ParameterError& error) {
    throw ParameterError("cannot write " + path + ": " + error.what());
  }
  return mesh_text(e, mesh, attributes);
}

std::vector<std::string> attributes_not_written(const std::string& path,
                                                const MeshAttributes& attributes) {
  const std::vector<const VertexAttribute*> held =
      held_attributes(io_detail::to_lower(io_detail::extension_of(path)), attributes);
  std::vector<std::string> names;
  for (const VertexAttribute& a : attributes.vertex)
    if (std::find(held.begin(), held.end(), &a) == held.end()) names.push_back(a.name);
  return names;
}

void write_mesh(const std::string& path, const Mesh& mesh, const Eigen::MatrixXd* vertex_colors) {
  write_file_atomic(path, mesh_file_contents(path, mesh, vertex_colors));
}

void write_mesh(const std::string& path, const Mesh& mesh, const MeshAttributes& attributes) {
  write_file_atomic(path, mesh_file_contents(path, mesh, attributes));
}

}  // namespace specsimp
