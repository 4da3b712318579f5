// SPDX-License-Identifier: GPL-3.0-or-later
#include "convert.h"

#include <specsimp/errors.h>

#include <pybind11/eigen.h>

#include <cstring>
#include <utility>
#include <vector>

namespace specsimp::python {

namespace {

/// `dst` (rows x 3, row-major, owned by C++) viewed as a numpy array, to copy into.
template <class T>
py::array writable_view(T* data, Eigen::Index rows) {
  // The capsule only keeps numpy from copying: the memory stays the caller's.
  py::capsule no_owner(data, [](void*) {});
  return py::array_t<T>({static_cast<py::ssize_t>(rows), py::ssize_t{3}}, data, no_owner);
}

void copy_into(py::array dst, const py::array& src) {
  py::module_::import("numpy").attr("copyto")(dst, src, py::arg("casting") = "unsafe");
}

}  // namespace

Mesh to_mesh(const py::array& V, const py::array& F) {
  if (V.ndim() != 2 || V.shape(1) != 3 || F.ndim() != 2 || F.shape(1) != 3)
    throw InputError("V and F must be n x 3 and m x 3 arrays");
  Mesh mesh;
  mesh.V.resize(V.shape(0), 3);
  mesh.F.resize(F.shape(0), 3);
  copy_into(writable_view(mesh.V.data(), mesh.V.rows()), V);
  copy_into(writable_view(mesh.F.data(), mesh.F.rows()), F);
  return mesh;
}

py::array_t<double> vertices_array(const MatrixX3d& V) {
  py::array_t<double> a({static_cast<py::ssize_t>(V.rows()), py::ssize_t{3}});
  if (V.size()) std::memcpy(a.mutable_data(), V.data(), sizeof(double) * V.size());
  return a;
}

py::array_t<int> faces_array(const MatrixX3i& F) {
  py::array_t<int> a({static_cast<py::ssize_t>(F.rows()), py::ssize_t{3}});
  if (F.size()) std::memcpy(a.mutable_data(), F.data(), sizeof(int) * F.size());
  return a;
}

py::array_t<double> dense_array(const Eigen::MatrixXd& A) {
  // Eigen is column-major: a Fortran-ordered array, one copy.
  py::array_t<double, py::array::f_style> a(
      {static_cast<py::ssize_t>(A.rows()), static_cast<py::ssize_t>(A.cols())});
  if (A.size()) std::memcpy(a.mutable_data(), A.data(), sizeof(double) * A.size());
  return a;
}

py::array_t<double> vector_array(const Eigen::VectorXd& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  if (v.size()) std::memcpy(a.mutable_data(), v.data(), sizeof(double) * v.size());
  return a;
}

py::array_t<int> index_array(const std::vector<Index>& v) {
  py::array_t<int> a(static_cast<py::ssize_t>(v.size()));
  if (!v.empty()) std::memcpy(a.mutable_data(), v.data(), sizeof(int) * v.size());
  return a;
}

py::tuple csr_parts(const Eigen::SparseMatrix<double>& A) {
  Eigen::SparseMatrix<double, Eigen::RowMajor, int> R = A;
  R.makeCompressed();
  const auto nnz = static_cast<py::ssize_t>(R.nonZeros());
  py::array_t<double> data(nnz);
  py::array_t<int> indices(nnz);
  py::array_t<int> indptr(static_cast<py::ssize_t>(R.rows()) + 1);
  if (nnz) {
    std::memcpy(data.mutable_data(), R.valuePtr(), sizeof(double) * nnz);
    std::memcpy(indices.mutable_data(), R.innerIndexPtr(), sizeof(int) * nnz);
  }
  std::memcpy(indptr.mutable_data(), R.outerIndexPtr(), sizeof(int) * (R.rows() + 1));
  return py::make_tuple(data, indices, indptr, py::make_tuple(R.rows(), R.cols()));
}

Eigen::SparseMatrix<double> from_csr_parts(const py::array& data, const py::array& indices,
                                           const py::array& indptr, Index rows, Index cols) {
  const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(data);
  const auto j = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(indices);
  const auto p = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(indptr);
  if (!d || !j || !p || p.size() != rows + 1 || d.size() != j.size())
    throw InputError("P: inconsistent sparse matrix");
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(d.size()));
  for (Index r = 0; r < rows; ++r) {
    const int begin = p.data()[r], end = p.data()[r + 1];
    if (begin < 0 || end < begin || end > d.size())
      throw InputError("P: inconsistent sparse matrix");
    for (int e = begin; e < end; ++e) {
      const int c = j.data()[e];
      if (c < 0 || c >= cols) throw InputError("P: column index out of range");
      triplets.emplace_back(r, c, d.data()[e]);
    }
  }
  Eigen::SparseMatrix<double> P(rows, cols);
  P.setFromTriplets(triplets.begin(), triplets.end());
  return P;
}

namespace {

constexpr std::pair<AttributeKind, const char*> kKindNames[] = {
    {AttributeKind::Color, "color"},
    {AttributeKind::Normal, "normal"},
    {AttributeKind::TexCoord, "texcoord"},
    {AttributeKind::Scalar, "scalar"}};
constexpr ScalarType kScalarTypes[] = {ScalarType::Int8,    ScalarType::UInt8,  ScalarType::Int16,
                                       ScalarType::UInt16,  ScalarType::Int32,  ScalarType::UInt32,
                                       ScalarType::Float32, ScalarType::Float64};

}  // namespace

MeshAttributes to_attributes(const py::list& items) {
  MeshAttributes out;
  for (const py::handle item : items) {
    const py::tuple t = item.cast<py::tuple>();
    VertexAttribute a;
    a.name = t[0].cast<std::string>();
    const std::string kind = t[1].cast<std::string>(), type = t[2].cast<std::string>();
    for (const auto& [k, name] : kKindNames)
      if (kind == name) a.kind = k;
    for (ScalarType s : kScalarTypes)
      if (type == scalar_type_name(s)) a.type = s;
    a.values = t[3].cast<Eigen::MatrixXd>();
    out.vertex.push_back(std::move(a));
  }
  return out;
}

py::list attributes_list(const MeshAttributes& attributes) {
  py::list out;
  for (const VertexAttribute& a : attributes.vertex) {
    const char* kind = "scalar";
    for (const auto& [k, name] : kKindNames)
      if (a.kind == k) kind = name;
    out.append(py::make_tuple(a.name, kind, scalar_type_name(a.type), dense_array(a.values)));
  }
  return out;
}

py::object json_to_python(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

}  // namespace specsimp::python
