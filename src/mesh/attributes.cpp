// SPDX-License-Identifier: GPL-3.0-or-later
/// @file attributes.cpp
/// Per-vertex attributes: their checks, their renumbering and their transfer through P.

#include <specsimp/attributes.h>
#include <specsimp/errors.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace specsimp {
namespace {

/// The range of an integer type (the whole line for the float types).
void type_range(ScalarType type, double* lo, double* hi) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  switch (type) {
    case ScalarType::Int8:
      *lo = -128, *hi = 127;
      return;
    case ScalarType::UInt8:
      *lo = 0, *hi = 255;
      return;
    case ScalarType::Int16:
      *lo = -32768, *hi = 32767;
      return;
    case ScalarType::UInt16:
      *lo = 0, *hi = 65535;
      return;
    case ScalarType::Int32:
      *lo = -2147483648.0, *hi = 2147483647.0;
      return;
    case ScalarType::UInt32:
      *lo = 0, *hi = 4294967295.0;
      return;
    case ScalarType::Float32:
    case ScalarType::Float64:
      *lo = -inf, *hi = inf;
      return;
  }
}

bool is_float(ScalarType type) {
  return type == ScalarType::Float32 || type == ScalarType::Float64;
}

/// Applies the kind's rule and the storage type's rounding to the values of `b`, carried
/// from those of `a`.
void apply_rules(const VertexAttribute& a, VertexAttribute& b) {
  Eigen::MatrixXd& X = b.values;
  if (b.kind == AttributeKind::Normal)
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      const double norm = X.row(i).norm();
      if (norm > 0) X.row(i) /= norm;
    }
  if (b.kind == AttributeKind::Color && is_float(b.type) && a.values.size() > 0) {
    // [0, 1], or the input's range where it is wider (a file storing 0-255 in floats).
    const double lo = std::min(0.0, a.values.minCoeff()), hi = std::max(1.0, a.values.maxCoeff());
    X = X.cwiseMax(lo).cwiseMin(hi);
  }
  X = X.unaryExpr([&](double x) { return to_storage(b.type, x); });
}

}  // namespace

double to_storage(ScalarType type, double value) {
  if (type == ScalarType::Float64) return value;
  if (type == ScalarType::Float32) {
    constexpr double most = std::numeric_limits<float>::max();
    return static_cast<float>(std::min(most, std::max(-most, value)));
  }
  double lo = 0, hi = 0;
  type_range(type, &lo, &hi);
  return std::min(hi, std::max(lo, std::nearbyint(value)));
}

const char* scalar_type_name(ScalarType type) {
  switch (type) {
    case ScalarType::Int8:
      return "char";
    case ScalarType::UInt8:
      return "uchar";
    case ScalarType::Int16:
      return "short";
    case ScalarType::UInt16:
      return "ushort";
    case ScalarType::Int32:
      return "int";
    case ScalarType::UInt32:
      return "uint";
    case ScalarType::Float32:
      return "float";
    case ScalarType::Float64:
      return "double";
  }
  return "double";
}

const VertexAttribute* MeshAttributes::find(const std::string& name) const {
  for (const VertexAttribute& a : vertex)
    if (a.name == name) return &a;
  return nullptr;
}

std::vector<std::string> column_names(const VertexAttribute& a) {
  if (!a.columns.empty()) return a.columns;
  const auto n = static_cast<std::size_t>(a.values.cols());
  static const std::vector<std::string> kColor{"red", "green", "blue", "alpha"},
      kNormal{"nx", "ny", "nz"}, kTexCoord{"s", "t", "r"};
  const std::vector<std::string>* names = a.kind == AttributeKind::Color      ? &kColor
                                          : a.kind == AttributeKind::Normal   ? &kNormal
                                          : a.kind == AttributeKind::TexCoord ? &kTexCoord
                                                                              : nullptr;
  if (names && n <= names->size()) return {names->begin(), names->begin() + n};
  if (n == 1) return {a.name};
  std::vector<std::string> out;
  for (std::size_t c = 0; c < n; ++c) out.push_back(a.name + "_" + std::to_string(c));
  return out;
}

void check_attributes(const MeshAttributes& attributes, Index vertices) {
  std::set<std::string> names;
  for (const VertexAttribute& a : attributes.vertex) {
    const std::string what = "attribute '" + a.name + "'";
    if (a.name.empty()) throw ParameterError("an attribute has no name");
    if (!names.insert(a.name).second) throw ParameterError(what + " is given twice");
    if (a.values.rows() != vertices)
      throw ParameterError(what + ": " + std::to_string(a.values.rows()) + " rows, expected " +
                           std::to_string(vertices) + " (one per vertex)");
    const Eigen::Index most = a.kind == AttributeKind::Color    ? 4
                              : a.kind == AttributeKind::Scalar ? std::numeric_limits<int>::max()
                                                                : 3;
    if (a.values.cols() < 1 || a.values.cols() > most)
      throw ParameterError(what + ": " + std::to_string(a.values.cols()) + " columns, expected 1" +
                           (most < 5 ? " to " + std::to_string(most) : " or more"));
    if (!a.columns.empty() && static_cast<Eigen::Index>(a.columns.size()) != a.values.cols())
      throw ParameterError(what + ": " + std::to_string(a.columns.size()) + " column names for " +
                           std::to_string(a.values.cols()) + " columns");
    if (!a.values.allFinite()) throw ParameterError(what + ": a value is not finite");
  }
}

MeshAttributes renumber_attributes(const MeshAttributes& attributes,
                                   const std::vector<Index>& source) {
  MeshAttributes out;
  out.dropped = attributes.dropped;
  for (const VertexAttribute& a : attributes.vertex) {
    VertexAttribute b = a;
    b.values.resize(static_cast<Eigen::Index>(source.size()), a.values.cols());
    for (std::size_t j = 0; j < source.size(); ++j) {
      if (source[j] < 0 || source[j] >= a.values.rows())
        throw ParameterError("attribute '" + a.name + "': vertex " + std::to_string(j) +
                             " comes from vertex " + std::to_string(source[j]) + " of " +
                             std::to_string(a.values.rows()));
      b.values.row(static_cast<Eigen::Index>(j)) = a.values.row(source[j]);
    }
    out.vertex.push_back(std::move(b));
  }
  return out;
}

MeshAttributes transfer_attributes(const MeshAttributes& attributes,
                                   const Eigen::SparseMatrix<double>& P) {
  MeshAttributes out;
  out.dropped = attributes.dropped;
  for (const VertexAttribute& a : attributes.vertex) {
    if (a.values.rows() != P.cols())
      throw ParameterError("attribute '" + a.name + "' has " + std::to_string(a.values.rows()) +
                           " rows but P has " + std::to_string(P.cols()) + " columns");
    VertexAttribute b = a;
    b.values = P * a.values;
    apply_rules(a, b);
    out.vertex.push_back(std::move(b));
  }
  return out;
}

}  // namespace specsimp
