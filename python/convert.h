// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Conversions between numpy arrays and the library's types for the Python module. The
// arrays reaching these functions were checked by specsimp/_arrays.py (shape, dtype,
// finite values, index range); each is converted once, straight into the library's
// matrices (numpy.copyto casts any dtype and memory order in one pass).
#include <specsimp/attributes.h>
#include <specsimp/mesh.h>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/SparseCore>
#include <string>

namespace specsimp::python {

namespace py = pybind11;

/// A mesh from checked vertex (n x 3) and face (m x 3) arrays of any numeric dtype.
Mesh to_mesh(const py::array& V, const py::array& F);

/// Vertex positions as an n x 3 float64 array (a copy owned by Python).
py::array_t<double> vertices_array(const MatrixX3d& V);
/// Faces as an m x 3 int32 array.
py::array_t<int> faces_array(const MatrixX3i& F);
/// A dense matrix or vector as a float64 array.
py::array_t<double> dense_array(const Eigen::MatrixXd& A);
py::array_t<double> vector_array(const Eigen::VectorXd& v);
/// An index vector as an int32 array.
py::array_t<int> index_array(const std::vector<Index>& v);

/// A sparse matrix as the tuple (data, indices, indptr, shape) of a CSR matrix with
/// sorted indices (what scipy.sparse.csr_matrix takes).
py::tuple csr_parts(const Eigen::SparseMatrix<double>& A);
/// A sparse matrix from checked CSR parts: float64 data, int32 indices and indptr.
Eigen::SparseMatrix<double> from_csr_parts(const py::array& data, const py::array& indices,
                                           const py::array& indptr, Index rows, Index cols);

/// Attributes from Python's list of (name, kind, type, values): kind "color", "normal",
/// "texcoord" or "scalar", type a PLY type name ("uchar", "float", ...), values an n x c
/// float64 array (checked by specsimp/__init__.py).
MeshAttributes to_attributes(const py::list& items);
/// Attributes as such a list, each (name, kind, type, values); values n x c float64.
py::list attributes_list(const MeshAttributes& attributes);

/// A JSON text as Python objects (json.loads).
py::object json_to_python(const std::string& text);

}  // namespace specsimp::python
