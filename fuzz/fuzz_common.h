// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Shared helpers of the libFuzzer targets (fuzz/README.md).
//
// The readers take a path, so each input is written to a per-process temporary file
// (in /dev/shm when it exists) with the extension that selects the reader. A target
// accepts specsimp's documented exceptions for bad input and lets anything else
// escape: libFuzzer then reports it (an uncaught exception aborts), as it reports
// crashes, leaks, sanitizer errors and timeouts.
#include <specsimp/attributes.h>
#include <specsimp/errors.h>
#include <specsimp/io.h>
#include <specsimp/mesh.h>

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace specsimp::fuzz {

/// Aborts (a libFuzzer finding) with a message when `ok` is false.
inline void require(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz invariant violated: %s\n", what);
    std::abort();
  }
}

/// Writes the input to a temporary file named *.<ext> and returns its path.
inline std::string write_temp(const uint8_t* data, size_t size, const char* ext) {
  static const std::string dir = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
  const std::string path =
      dir + "/specsimp_fuzz_" + std::to_string(::getpid()) + "." + ext;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  require(f != nullptr, "cannot create the temporary input file");
  if (size > 0) require(std::fwrite(data, 1, size, f) == size, "short write");
  std::fclose(f);
  return path;
}

/// What every mesh a reader returns must satisfy.
inline void check_read_mesh(const Mesh& m) {
  require(m.num_faces() > 0, "a read mesh has faces");
  require(m.V.allFinite(), "coordinates are finite");
  require(m.F.minCoeff() >= 0 && m.F.maxCoeff() < m.num_vertices(), "indices in range");
  for (Index f = 0; f < m.num_faces(); ++f)
    require(m.F(f, 0) != m.F(f, 1) && m.F(f, 1) != m.F(f, 2) && m.F(f, 0) != m.F(f, 2),
            "faces have three distinct corners");
  std::vector<char> used(static_cast<size_t>(m.num_vertices()), 0);
  for (Index f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) used[static_cast<size_t>(m.F(f, c))] = 1;
  for (char u : used) require(u != 0, "no unreferenced vertex is returned");
}

/// The mesh read with its attributes, as read_mesh reads it, and a row per vertex in
/// each attribute, finite values.
inline void check_read_attributes(const std::string& path) {
  MeshAttributes attributes;
  const Mesh m = read_mesh_with_attributes(path, &attributes);
  check_read_mesh(m);
  for (const VertexAttribute& a : attributes.vertex)
    require(a.values.rows() == m.num_vertices() && a.values.cols() > 0 && a.values.allFinite(),
            "attributes have a finite row per vertex");
  check_attributes(attributes, m.num_vertices());
}

}  // namespace specsimp::fuzz

/// Defines LLVMFuzzerTestOneInput for the mesh reader selected by extension EXT: read_mesh,
/// then read_mesh_with_attributes.
#define SPECSIMP_MESH_READER_FUZZER(EXT)                                    \
  extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { \
    const std::string path = specsimp::fuzz::write_temp(data, size, EXT);   \
    try {                                                                   \
      specsimp::fuzz::check_read_mesh(specsimp::read_mesh(path));           \
    } catch (const specsimp::InputError&) {                                 \
    }                                                                       \
    try {                                                                   \
      specsimp::fuzz::check_read_attributes(path);                          \
    } catch (const specsimp::InputError&) {                                 \
    }                                                                       \
    return 0;                                                               \
  }
