// SPDX-License-Identifier: GPL-3.0-or-later
// Every valid PLY layout reads (issue: PLY files in unusual but legal layouts were
// refused or read without bound). A generated corpus: every scalar type for x, y and z,
// for list lengths and for face indices; extra scalar and list properties on both
// elements, in several orders; extra elements; ASCII, binary little and big endian.
#include <specsimp/errors.h>
#include <specsimp/io.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "temp_dir.h"
#include "test_meshes.h"

namespace specsimp {
namespace {

namespace fs = std::filesystem;

enum class Encoding { ascii, binary_le, binary_be };

struct Type {
  const char* name;
  int bytes;
  bool integral;
  bool is_signed;
};

const Type kTypes[] = {
    {"char", 1, true, true},    {"uchar", 1, true, false},  {"short", 2, true, true},
    {"ushort", 2, true, false}, {"int", 4, true, true},     {"uint", 4, true, false},
    {"float", 4, false, true},  {"double", 8, false, true}, {"int8", 1, true, true},
    {"uint8", 1, true, false},  {"int16", 2, true, true},   {"uint16", 2, true, false},
    {"int32", 4, true, true},   {"uint32", 4, true, false}, {"float32", 4, false, true},
    {"float64", 8, false, true}};

/// Appends one value of `type` in `encoding` (ASCII: a token and a space).
void put(std::string& out, const Type& type, double value, Encoding encoding) {
  if (encoding == Encoding::ascii) {
    char buffer[40];
    if (type.integral)
      std::snprintf(buffer, sizeof buffer, "%lld ", static_cast<long long>(value));
    else
      std::snprintf(buffer, sizeof buffer, "%.17g ", value);
    out += buffer;
    return;
  }
  unsigned char b[8];
  std::uint64_t u = 0;
  if (!type.integral && type.bytes == 4) {
    const float f = static_cast<float>(value);
    std::uint32_t u32;
    std::memcpy(&u32, &f, 4);
    u = u32;
  } else if (!type.integral) {
    std::memcpy(&u, &value, 8);
  } else {
    u = static_cast<std::uint64_t>(static_cast<long long>(value));
  }
  for (int i = 0; i < type.bytes; ++i) b[i] = static_cast<unsigned char>(u >> (8 * i));
  for (int i = 0; i < type.bytes; ++i)
    out += static_cast<char>(encoding == Encoding::binary_be ? b[type.bytes - 1 - i] : b[i]);
}

/// A unit cube with quad faces and integer coordinates: exact in every scalar type.
struct Cube {
  std::vector<std::array<double, 3>> points{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  std::vector<std::vector<int>> faces{{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                      {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
};

/// How the file lays its properties out.
enum class Layout {
  plain,           ///< x y z; vertex_indices
  extras,          ///< scalar and list properties around the needed ones, an extra element
  shuffled,        ///< z x y, the face element first, a list before vertex_indices
  leading_element  ///< an element with a list property before everything
};

std::string ply_file(const Cube& cube, const Type& coord, const Type& count, const Type& index,
                     Encoding encoding, Layout layout) {
  const char* format = encoding == Encoding::ascii       ? "ascii"
                       : encoding == Encoding::binary_le ? "binary_little_endian"
                                                         : "binary_big_endian";
  const std::string c = coord.name, n = count.name, i = index.name;
  const Type& dbl = kTypes[7];
  const Type& uch = kTypes[1];
  const Type& flt = kTypes[6];
  const Type& sint = kTypes[4];
  const std::string nv = std::to_string(cube.points.size()), nf = std::to_string(cube.faces.size());
  std::string vertex_header, face_header,
      header = std::string("ply\nformat ") + format + " 1.0\ncomment generated layout\n";
  switch (layout) {
    case Layout::plain:
    case Layout::leading_element:
      vertex_header = "element vertex " + nv + "\nproperty " + c + " x\nproperty " + c +
                      " y\nproperty " + c + " z\n";
      face_header = "element face " + nf + "\nproperty list " + n + " " + i + " vertex_indices\n";
      break;
    case Layout::extras:
      vertex_header = "element vertex " + nv + "\nproperty double nx\nproperty " + c +
                      " x\nproperty " + c + " y\nproperty list " + n + " float junk\nproperty " +
                      c + " z\nproperty double red\nproperty uchar alpha\n";
      face_header = "element face " + nf + "\nproperty list " + n + " float texcoord\n" +
                    "property list " + n + " " + i + " vertex_indices\nproperty int flags\n";
      break;
    case Layout::shuffled:
      vertex_header = "element vertex " + nv + "\nproperty " + c + " z\nproperty " + c +
                      " x\nproperty uchar red\nproperty " + c + " y\n";
      face_header = "element face " + nf + "\nproperty list " + n + " " + i +
                    " vertex_index\nproperty list uchar double extra\n";
      break;
  }
  std::string vertices, faces, extra_element;
  for (const auto& p : cube.points) {
    switch (layout) {
      case Layout::plain:
      case Layout::leading_element:
        for (double v : p) put(vertices, coord, v, encoding);
        break;
      case Layout::extras:
        put(vertices, dbl, 0.5, encoding);
        put(vertices, coord, p[0], encoding);
        put(vertices, coord, p[1], encoding);
        put(vertices, count, 2, encoding);
        put(vertices, flt, 1.25, encoding);
        put(vertices, flt, -3.5, encoding);
        put(vertices, coord, p[2], encoding);
        put(vertices, dbl, 0.75, encoding);
        put(vertices, uch, 255, encoding);
        break;
      case Layout::shuffled:
        put(vertices, coord, p[2], encoding);
        put(vertices, coord, p[0], encoding);
        put(vertices, uch, 7, encoding);
        put(vertices, coord, p[1], encoding);
        break;
    }
    if (encoding == Encoding::ascii) vertices += '\n';
  }
  for (const auto& f : cube.faces) {
    if (layout == Layout::extras) {
      put(faces, count, 2, encoding);
      put(faces, flt, 0.5, encoding);
      put(faces, flt, 0.25, encoding);
    }
    put(faces, count, static_cast<double>(f.size()), encoding);
    for (int v : f) put(faces, index, v, encoding);
    if (layout == Layout::extras) put(faces, sint, -1, encoding);
    if (layout == Layout::shuffled) {
      put(faces, uch, 1, encoding);
      put(faces, dbl, 2.5, encoding);
    }
    if (encoding == Encoding::ascii) faces += '\n';
  }
  if (layout == Layout::extras) {
    header += vertex_header + "element edge 2\nproperty int vertex1\nproperty int vertex2\n" +
              face_header;
    for (int e = 0; e < 4; ++e) put(extra_element, sint, e, encoding);
    return header + "end_header\n" + vertices + extra_element + faces;
  }
  if (layout == Layout::shuffled)
    return header + face_header + vertex_header + "end_header\n" + faces + vertices;
  if (layout == Layout::leading_element) {
    header += "element material 2\nproperty list uchar uchar name\nproperty float shininess\n";
    for (int m = 0; m < 2; ++m) {
      put(extra_element, uch, 3, encoding);
      for (int k = 0; k < 3; ++k) put(extra_element, uch, 'a' + k, encoding);
      put(extra_element, flt, 0.5, encoding);
    }
    return header + vertex_header + face_header + "end_header\n" + extra_element + vertices + faces;
  }
  return header + vertex_header + face_header + "end_header\n" + vertices + faces;
}

/// With SPECSIMP_PLY_SEEDS=DIR, every 301st generated file is written to DIR as well:
/// how fuzz/corpus/fuzz_read_ply/layout_*.ply were made.
void write_seed(int number, const std::string& bytes, const Type& coord, const Type& count,
                const Type& index, Encoding encoding, Layout layout) {
  constexpr int kEvery = 301;  // prime to the 12 encodings x layouts
  const char* dir = std::getenv("SPECSIMP_PLY_SEEDS");
  if (!dir || number % kEvery != 0) return;
  const char* encodings[] = {"ascii", "binle", "binbe"};
  const char* layouts[] = {"plain", "extras", "shuffled", "leading"};
  const std::string name = std::string("layout_") + encodings[static_cast<int>(encoding)] + "_" +
                           layouts[static_cast<int>(layout)] + "_" + coord.name + "_" + count.name +
                           "_" + index.name + ".ply";
  std::ofstream(fs::path(dir) / name, std::ios::binary) << bytes;
}

class PlyLayouts : public test::TempDirTest {
 protected:
  std::string write(const std::string& bytes) {
    return TempDirTest::write("l" + std::to_string(count_++) + ".ply", bytes);
  }
  int count_ = 0;
};

TEST_F(PlyLayouts, EveryTypeEncodingAndLayoutReadsTheSameCube) {
  const Cube cube;
  // Every coordinate type with every list length type, and every length type with every
  // index type (the third type cycles): each type name meets each other one.
  std::vector<const Type*> integral;
  for (const Type& t : kTypes)
    if (t.integral) integral.push_back(&t);
  std::vector<std::array<const Type*, 3>> triples;
  for (std::size_t c = 0; c < std::size(kTypes); ++c)
    for (std::size_t n = 0; n < integral.size(); ++n)
      triples.push_back({&kTypes[c], integral[n], integral[(c + n) % integral.size()]});
  for (std::size_t n = 0; n < integral.size(); ++n)
    for (std::size_t i = 0; i < integral.size(); ++i)
      triples.push_back({&kTypes[(n + i) % std::size(kTypes)], integral[n], integral[i]});
  int layouts = 0;
  for (const auto& [coord_type, count_type, index_type] : triples) {
    const Type& coord = *coord_type;
    const Type& count = *count_type;
    const Type& index = *index_type;
    for (Encoding encoding : {Encoding::ascii, Encoding::binary_le, Encoding::binary_be})
      for (Layout layout :
           {Layout::plain, Layout::extras, Layout::shuffled, Layout::leading_element}) {
        const std::string bytes = ply_file(cube, coord, count, index, encoding, layout);
        SCOPED_TRACE(std::string(coord.name) + " " + count.name + " " + index.name + " enc " +
                     std::to_string(static_cast<int>(encoding)) + " layout " +
                     std::to_string(static_cast<int>(layout)) + "\n" +
                     bytes.substr(0, bytes.find("end_header")));
        ReadInfo info;
        Mesh m;
        ASSERT_NO_THROW(m = read_mesh(write(bytes), &info));
        write_seed(layouts, bytes, coord, count, index, encoding, layout);
        ASSERT_EQ(m.num_vertices(), 8);
        ASSERT_EQ(m.num_faces(), 12);
        EXPECT_EQ(info.triangulated_polygons, 6);
        for (Index v = 0; v < 8; ++v)
          for (int k = 0; k < 3; ++k) ASSERT_EQ(m.V(v, k), cube.points[v][k]);
        for (std::size_t f = 0; f < cube.faces.size(); ++f)
          for (int t = 0; t < 2; ++t) {  // fan (0 1 2), (0 2 3)
            const Index row = static_cast<Index>(2 * f + t);
            ASSERT_EQ(m.F(row, 0), cube.faces[f][0]);
            ASSERT_EQ(m.F(row, 1), cube.faces[f][1 + t]);
            ASSERT_EQ(m.F(row, 2), cube.faces[f][2 + t]);
          }
        ++layouts;
      }
  }
  EXPECT_EQ(layouts, (16 * 12 + 12 * 12) * 3 * 4);
}

TEST_F(PlyLayouts, NegativeListLengthsAndIndicesAreRefused) {
  const Cube cube;
  const Type& sint = kTypes[4];
  for (Encoding encoding : {Encoding::ascii, Encoding::binary_le, Encoding::binary_be}) {
    // The last face's last index becomes -1; then the last face gets two corners.
    Cube bad = cube;
    bad.faces.back().back() = -1;
    EXPECT_THROW(read_mesh(write(ply_file(bad, kTypes[6], sint, sint, encoding, Layout::plain))),
                 InputError);
    Cube tiny = cube;
    tiny.faces.back() = {0, 1};
    EXPECT_THROW(read_mesh(write(ply_file(tiny, kTypes[6], sint, sint, encoding, Layout::plain))),
                 InputError);
  }
}

}  // namespace
}  // namespace specsimp

namespace specsimp {
namespace {

// The valid PLY files an outside robustness run found refused, read without bound, or
// answered with dozens of lines (tests/data/robust/README.md): each reads, at once.
TEST(RobustFindings, EveryValidPlyReads) {
  int files = 0;
  for (const auto& entry : fs::directory_iterator(test::data_path("robust"))) {
    if (entry.path().extension() != ".ply") continue;
    SCOPED_TRACE(entry.path().string());
    ReadInfo info;
    Mesh m;
    ASSERT_NO_THROW(m = read_mesh(entry.path().string(), &info));
    EXPECT_GE(info.file_vertices, 24);
    EXPECT_GE(m.num_faces(), 44);
    EXPECT_TRUE(m.V.allFinite());
    ++files;
  }
  EXPECT_EQ(files, 17);
}

}  // namespace
}  // namespace specsimp
