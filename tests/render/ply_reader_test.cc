// ParsePly: ASCII and both binary byte orders read the same mesh; every kind
// of bad file is one MeshError line naming the file and what is wrong; the
// hostile-mesh issue's file is refused at once; damaged files never escape
// as anything but a MeshError.
#include "render/ply_reader.h"

#include "common/hostile_ply.h"
#include "render/mesh_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kFile = "models/obj_000001.ply";

/// The message ParsePly refuses `bytes` with, or "<accepted>".
std::string ErrorOf(std::string_view bytes, double scale = 0.001) {
  try {
    (void)ParsePly(bytes, kFile, scale);
  } catch (const MeshError& error) {
    return error.what();
  }
  return "<accepted>";
}

// A square pyramid in millimetres: a quad base and four triangles.
const std::vector<Eigen::Vector3d> kPyramidVertices = {{0, 0, 0}, {10, 0, 0}, {10, 10, 0}, {0, 10, 0}, {5, 5, 8}};
const std::vector<std::vector<int>> kPyramidFaces = {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};
// The base split from its first corner (it is convex), then the sides.
const std::vector<Eigen::Vector3i> kPyramidTriangles = {{0, 3, 2}, {0, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}};

void ExpectPyramid(const TriangleMesh& mesh, double scale) {
  ASSERT_EQ(mesh.vertices.size(), kPyramidVertices.size());
  for (std::size_t i = 0; i < kPyramidVertices.size(); ++i)
    EXPECT_EQ(mesh.vertices[i], scale * kPyramidVertices[i]) << "vertex " << i;
  EXPECT_EQ(mesh.triangles, kPyramidTriangles);
}

/// The pyramid as ASCII PLY with everything a real file has besides: comments,
/// obj_info, normals, colours and texture coordinates, an element before the
/// vertices and one between vertices and faces with a list, a face property.
std::string AsciiPyramid(const std::string& newline = "\n") {
  std::ostringstream ply;
  const auto line = [&](const std::string& text) { ply << text << newline; };
  line("ply");
  line("format ascii 1.0");
  line("comment made by hand");
  line("obj_info a pyramid");
  line("element material 1");
  line("property uchar ambient_red");
  line("property list uchar float coefficients");
  line("element vertex 5");
  line("property float x");
  line("property float nx");
  line("property float y");
  line("property float z");
  line("property uchar red");
  line("property float s");
  line("property float t");
  line("element edge 2");
  line("property int vertex1");
  line("property int vertex2");
  line("property list uint8 int32 tags");
  line("element face 5");
  line("property uchar flags");
  line("property list uchar int vertex_indices");
  line("property list uchar float texcoord");
  line("end_header");
  line("200 3 0.5 0.25 1");
  for (const auto& v : kPyramidVertices) line(std::to_string(v.x()) + " 0.577 " + std::to_string(v.y()) + " " + std::to_string(v.z()) + " 255 0.5 0.5");
  line("0 1 0");
  line("1 2 2 7 8");
  for (const auto& face : kPyramidFaces) {
    std::string text = "1 " + std::to_string(face.size());
    for (const int v : face) text += " " + std::to_string(v);
    line(text + " 2 0.1 0.2");
  }
  return ply.str();
}

/// A binary PLY body, its scalars in either byte order.
class BinaryBody {
 public:
  explicit BinaryBody(bool big_endian) : big_endian_(big_endian) {}

  template <class T>
  BinaryBody& Put(T value) {
    static_assert(std::is_arithmetic_v<T>);
    std::uint64_t bits = 0;
    if constexpr (sizeof(T) == 1) {
      std::uint8_t b;
      std::memcpy(&b, &value, 1);
      bits = b;
    } else if constexpr (sizeof(T) == 2) {
      std::uint16_t b;
      std::memcpy(&b, &value, 2);
      bits = b;
    } else if constexpr (sizeof(T) == 4) {
      std::uint32_t b;
      std::memcpy(&b, &value, 4);
      bits = b;
    } else {
      std::memcpy(&bits, &value, 8);
    }
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      const std::size_t shift = big_endian_ ? sizeof(T) - 1 - i : i;
      bytes_ += static_cast<char>((bits >> (8 * shift)) & 0xff);
    }
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  bool big_endian_;
  std::string bytes_;
};

std::string BinaryPyramid(bool big_endian) {
  std::string header = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                       " 1.0\ncomment binary\n"
                       "element vertex 5\nproperty double x\nproperty float32 nx\nproperty int16 y\n"
                       "property float z\nproperty list uchar uchar extra\n"
                       "element junk 2\nproperty list ushort double values\nproperty char c\n"
                       "element face 5\nproperty list uint16 uint32 vertex_index\nproperty uchar flags\n"
                       "end_header\n";
  BinaryBody body(big_endian);
  for (const auto& v : kPyramidVertices) {
    body.Put<double>(v.x()).Put<float>(0.5f).Put<std::int16_t>(static_cast<std::int16_t>(v.y())).Put<float>(static_cast<float>(v.z()));
    body.Put<std::uint8_t>(2).Put<std::uint8_t>(9).Put<std::uint8_t>(9);
  }
  body.Put<std::uint16_t>(1).Put<double>(3.5).Put<std::int8_t>(-1);
  body.Put<std::uint16_t>(0).Put<std::int8_t>(5);
  for (const auto& face : kPyramidFaces) {
    body.Put<std::uint16_t>(static_cast<std::uint16_t>(face.size()));
    for (const int v : face) body.Put<std::uint32_t>(static_cast<std::uint32_t>(v));
    body.Put<std::uint8_t>(0);
  }
  return header + body.bytes();
}

TEST(PlyReader, AsciiReadsTheMeshAndSkipsEverythingElse) { ExpectPyramid(ParsePly(AsciiPyramid(), kFile, 0.001), 0.001); }

TEST(PlyReader, AsciiWithCrlfLineEndings) { ExpectPyramid(ParsePly(AsciiPyramid("\r\n"), kFile, 0.001), 0.001); }

TEST(PlyReader, BinaryLittleEndian) { ExpectPyramid(ParsePly(BinaryPyramid(false), kFile, 0.001), 0.001); }

TEST(PlyReader, BinaryBigEndian) { ExpectPyramid(ParsePly(BinaryPyramid(true), kFile, 2.0), 2.0); }

TEST(PlyReader, EveryScalarTypeHoldsCoordinatesAndEveryIntegerTypeIndices) {
  const std::vector<std::string> types = {"char",  "int8",   "uchar", "uint8",   "short",  "int16",  "ushort", "uint16",
                                          "int",   "int32",  "uint",  "uint32",  "float",  "float32", "double", "float64"};
  for (const std::string& type : types) {
    const bool integer = type.find("float") == std::string::npos && type != "double";
    for (const bool big_endian : {false, true}) {
      std::string ply = std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
                        " 1.0\nelement vertex 3\nproperty " + type + " x\nproperty " + type + " y\nproperty " + type +
                        " z\nelement face 1\nproperty list " + (integer ? type : "uchar") + " " +
                        (integer ? type : "int") + " vertex_indices\nend_header\n";
      BinaryBody body(big_endian);
      const auto put = [&](int value, const std::string& as) {
        if (as == "char" || as == "int8") body.Put<std::int8_t>(static_cast<std::int8_t>(value));
        if (as == "uchar" || as == "uint8") body.Put<std::uint8_t>(static_cast<std::uint8_t>(value));
        if (as == "short" || as == "int16") body.Put<std::int16_t>(static_cast<std::int16_t>(value));
        if (as == "ushort" || as == "uint16") body.Put<std::uint16_t>(static_cast<std::uint16_t>(value));
        if (as == "int" || as == "int32") body.Put<std::int32_t>(value);
        if (as == "uint" || as == "uint32") body.Put<std::uint32_t>(static_cast<std::uint32_t>(value));
        if (as == "float" || as == "float32") body.Put<float>(static_cast<float>(value));
        if (as == "double" || as == "float64") body.Put<double>(value);
      };
      const int coordinates[3][3] = {{1, 2, 3}, {4, 5, 6}, {7, 8, 100}};
      for (const auto& v : coordinates)
        for (const int c : v) put(c, type);
      put(3, integer ? type : "uchar");
      for (int i = 2; i >= 0; --i) put(i, integer ? type : "int");
      const TriangleMesh mesh = ParsePly(ply + body.bytes(), kFile, 1.0);
      ASSERT_EQ(mesh.vertices.size(), 3u) << type;
      EXPECT_EQ(mesh.vertices[2], Eigen::Vector3d(7, 8, 100)) << type << (big_endian ? " big" : " little");
      ASSERT_EQ(mesh.triangles.size(), 1u);
      EXPECT_EQ(mesh.triangles[0], Eigen::Vector3i(2, 1, 0)) << type;
    }
  }
}

TEST(PlyReader, WritePlyMeshOutputReadsBack) {
  std::mt19937_64 generator(11);
  std::uniform_real_distribution<double> coordinate(-0.12, 0.12);
  TriangleMesh mesh;
  for (int i = 0; i < 50; ++i) mesh.vertices.emplace_back(coordinate(generator), coordinate(generator), coordinate(generator));
  for (int i = 0; i + 2 < 50; ++i) mesh.triangles.emplace_back(i, i + 2, i + 1);
  const fs::path path = fs::temp_directory_path() / ("motive_ply_reader_" + std::to_string(::getpid()) + ".ply");
  WritePlyMesh(path.string(), mesh, 1000.0);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(path);

  const TriangleMesh loaded = ParsePly(bytes, path.string(), 0.001);
  ASSERT_EQ(loaded.vertices.size(), mesh.vertices.size());
  EXPECT_EQ(loaded.triangles, mesh.triangles);
  // Millimetres written with 9 digits, read as float: within half a float's
  // step at 120 mm (3.8e-6 mm).
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    EXPECT_LT((loaded.vertices[i] - mesh.vertices[i]).cwiseAbs().maxCoeff(), 1e-8) << "vertex " << i;
}

std::string AsciiMesh(const std::string& vertices_text, int num_vertices, const std::string& faces_text, int num_faces,
                      const std::string& vertex_properties = "property float x\nproperty float y\nproperty float z\n") {
  return "ply\nformat ascii 1.0\nelement vertex " + std::to_string(num_vertices) + "\n" + vertex_properties +
         "element face " + std::to_string(num_faces) + "\nproperty list uchar int vertex_indices\nend_header\n" +
         vertices_text + faces_text;
}

TEST(PlyReader, AConcaveQuadIsSplitFromItsReflexCornerAndPolygonsFanned) {
  // A dart: corner 1, at (4, 1), points inwards.
  const std::string dart = "0 0 0\n4 1 0\n8 0 0\n4 8 0\n";
  EXPECT_EQ(ParsePly(AsciiMesh(dart, 4, "4 0 1 2 3\n", 1), kFile, 1.0).triangles,
            (std::vector<Eigen::Vector3i>{{1, 2, 3}, {1, 3, 0}}));
  const std::string pentagon = "0 0 0\n10 0 0\n13 8 0\n5 14 0\n-3 8 0\n";
  EXPECT_EQ(ParsePly(AsciiMesh(pentagon, 5, "5 0 1 2 3 4\n", 1), kFile, 1.0).triangles,
            (std::vector<Eigen::Vector3i>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
}

TEST(PlyReader, VerticesAreThoseFacesUseWithEqualPositionsMerged) {
  // Vertex 3 repeats vertex 0; vertex 4 is used by a line only; vertex 5 by
  // nothing; vertex 6 by a triangle, and it repeats vertex 7, which comes
  // later but is used first.
  const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n0 0 0\n5 5 5\n99 99 99\n7 7 7\n7 7 7\n";
  const TriangleMesh mesh =
      ParsePly(AsciiMesh(vertices, 8, "3 3 1 2\n3 0 7 2\n2 1 4\n0\n3 6 1 0\n", 5), kFile, 1.0);
  EXPECT_EQ(mesh.vertices, (std::vector<Eigen::Vector3d>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 5, 5}, {7, 7, 7}}));
  EXPECT_EQ(mesh.triangles, (std::vector<Eigen::Vector3i>{{0, 1, 2}, {0, 4, 2}, {4, 1, 0}}));
}

TEST(PlyReader, FacesMayComeBeforeTheVertices) {
  const std::string ply =
      "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_index\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n";
  const TriangleMesh mesh = ParsePly(ply, kFile, 1.0);
  EXPECT_EQ(mesh.triangles, (std::vector<Eigen::Vector3i>{{0, 1, 2}}));
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3d(1, 0, 0));
}

TEST(PlyReader, NegativeZeroBecomesZeroAndPlusSignsAndExponentsRead) {
  const TriangleMesh mesh = ParsePly(AsciiMesh("-0 -0.0 +2\n1.5e1 0 0\n0 -1E-1 0\n", 3, "3 0 1 2\n", 1), kFile, 1.0);
  EXPECT_FALSE(std::signbit(mesh.vertices[0].x()));
  EXPECT_FALSE(std::signbit(mesh.vertices[0].y()));
  EXPECT_EQ(mesh.vertices[0].z(), 2.0);
  EXPECT_EQ(mesh.vertices[1].x(), 15.0);
  EXPECT_EQ(mesh.vertices[2].y(), static_cast<double>(-0.1f));  // a float property: the nearest float
}

TEST(PlyReader, DataAfterTheLastElementIsIgnored) {
  const std::string ascii = AsciiMesh("0 0 0\n1 0 0\n0 1 0\n", 3, "3 0 1 2\n", 1) + "garbage \x01\x02 after it\n";
  EXPECT_EQ(ParsePly(ascii, kFile, 1.0).triangles.size(), 1u);
  EXPECT_EQ(ParsePly(BinaryPyramid(false) + std::string(100, '\xff'), kFile, 1.0).triangles.size(), 6u);
}

struct Refusal {
  const char* name;
  std::string bytes;
  std::string message;  ///< expected in the error
};

std::vector<Refusal> Refusals() {
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const std::string tri = "0 0 0\n1 0 0\n0 1 0\n";
  const std::string big_list_header = "ply\nformat binary_big_endian 1.0\nelement vertex 1\n" + xyz +
                                      "element face 1\nproperty list uint32 int vertex_indices\nend_header\n";
  // A face whose flags, after its corners, are missing.
  const std::string flags_header = "ply\nformat binary_little_endian 1.0\nelement vertex 3\n" + xyz +
                                   "element face 1\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
                                   "end_header\n";
  return {
      {"not_ply", "PLY is not spelled like this\n", "not a PLY file: its first line is 'PLY is not spelled like this', not 'ply'"},
      {"truncated_header", "ply\nformat ascii 1.0\nelement vert", "the file ends inside its header, before end_header"},
      {"missing_end_header", "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz + tri,
       "line 7: expected comment, element, property or end_header, found '0 0 0'"},
      {"header_longer_than_64_kib", "ply\nformat ascii 1.0\n" + std::string(70000, 'c') + "\n",
       "no end_header line in the first 64 KiB: the header does not end"},
      {"no_format", "ply\nelement vertex 3\n", "line 2: expected the format line, found 'element vertex 3'"},
      {"unknown_format", "ply\nformat binary_middle_endian 1.0\n",
       "line 2: unknown format 'binary_middle_endian' (expected ascii, binary_little_endian or binary_big_endian)"},
      {"unknown_version", "ply\nformat ascii 2.0\n", "line 2: PLY version '2.0' is not supported (only 1.0)"},
      {"second_format", "ply\nformat ascii 1.0\nformat ascii 1.0\n", "line 3: a second format line"},
      {"unknown_keyword", "ply\nformat ascii 1.0\nelemental vertex 3\n",
       "line 3: expected comment, element, property or end_header, found 'elemental vertex 3'"},
      {"unknown_type", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float3 x\n",
       "line 4: unknown type 'float3' (of property 'x')"},
      {"property_before_element", "ply\nformat ascii 1.0\nproperty float x\n", "line 3: a property before any element"},
      {"second_property_x", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty double x\n",
       "line 5: element 'vertex' has a second property 'x'"},
      {"second_vertex_element", "ply\nformat ascii 1.0\nelement vertex 3\nelement vertex 3\n",
       "line 4: a second element 'vertex'"},
      {"count_not_a_number", "ply\nformat ascii 1.0\nelement vertex -3\n",
       "line 3: the count of element 'vertex' is '-3', not an integer from 0 to 2^64-1"},
      {"count_beyond_64_bits", "ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\n",
       "the count of element 'vertex' is '99999999999999999999999', not an integer"},
      {"no_vertex_element", "ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n",
       "the header declares no vertex element"},
      {"missing_z", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
       "element 'vertex' has no property 'z'"},
      {"x_is_a_list",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar float x\nproperty float y\nproperty float z\nend_header\n",
       "line 4: vertex property 'x' is a list, not a number"},
      {"list_count_type_float",
       "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz + "element face 1\nproperty list float int vertex_indices\nend_header\n",
       "line 8: list 'vertex_indices' of element 'face' has count type 'float', not an integer type"},
      {"list_index_type_double",
       "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz + "element face 1\nproperty list uchar double vertex_indices\nend_header\n",
       "line 8: list 'vertex_indices' of element 'face' has index type 'double', not an integer type"},
      {"skipped_list_with_float_count",
       "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz + "element edge 1\nproperty list double int corners\nend_header\n",
       "line 8: list 'corners' of element 'edge' has count type 'double', not an integer type"},
      {"faces_without_vertex_indices",
       "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz + "element face 1\nproperty list uchar int corners\nend_header\n",
       "line 7: element 'face' has no list vertex_indices (or vertex_index)"},
      {"vertex_indices_not_a_list",
       "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz + "element face 1\nproperty int vertex_indices\nend_header\n",
       "line 8: face property 'vertex_indices' is a number, not a list of vertex indices"},
      {"both_index_lists",
       "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz +
           "element face 1\nproperty list uchar int vertex_indices\nproperty list uchar int vertex_index\nend_header\n",
       "line 9: element 'face' has both vertex_indices and vertex_index"},
      {"more_vertices_than_a_mesh_may_have", "ply\nformat ascii 1.0\nelement vertex 16777217\n" + xyz + "end_header\n",
       "line 3: 16777217 vertices are more than the 16777216 a mesh may have"},
      {"ascii_counts_larger_than_the_file", AsciiMesh(tri, 1000000, "3 0 1 2\n", 1),
       "line 3: 1000000 'vertex' elements need at least 6000000 bytes, but only 26 bytes of the file are left for them"},
      {"binary_counts_larger_than_the_file",
       "ply\nformat binary_little_endian 1.0\nelement vertex 3\n" + xyz + "element face 1000\n"
           "property list uchar int vertex_indices\nend_header\n" + std::string(36 + 13, '\0'),
       "line 7: 1000 'face' elements need at least 1000 bytes, but only 13 bytes of the file are left for them"},
      {"counts_overflowing_64_bits",
       "ply\nformat binary_little_endian 1.0\nelement junk 18446744073709551615\nproperty double a\n"
       "element vertex 1\n" + xyz + "end_header\n",
       "line 3: 18446744073709551615 'junk' elements need more than 2^64 bytes"},
      {"list_longer_than_the_file", AsciiMesh(tri, 3, "200 0 1 2\n", 1),
       "face 0 (line 13): list 'vertex_indices' has 200 entries, more than the rest of the file holds"},
      {"binary_list_longer_than_the_file", big_list_header + std::string(12, '\0') + "\xff\xff\xff\xff" + std::string(12, '\0'),
       "face 0 (byte " + std::to_string(big_list_header.size() + 16) +
           "): list 'vertex_indices' has 4294967295 entries, more than the rest of the file holds"},
      {"index_out_of_range", AsciiMesh(tri, 3, "3 0 1 3\n", 1),
       "face 0 (line 13): vertex index 3 is out of range (the file has 3 vertices)"},
      {"negative_index", AsciiMesh(tri, 3, "3 0 -1 2\n", 1),
       "face 0 (line 13): vertex index -1 is out of range (the file has 3 vertices)"},
      {"negative_list_count",
       "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz + "element face 1\nproperty list char int vertex_indices\nend_header\n" +
           tri + "-3 0 1 2\n",
       "face 0 (line 13): list 'vertex_indices' has a negative count, -3"},
      {"nan_coordinate", AsciiMesh("0 0 0\n1 nan 0\n0 1 0\n", 3, "3 0 1 2\n", 1),
       "vertex 1 (line 11): coordinate y is nan, not a finite number"},
      {"infinite_coordinate", AsciiMesh("0 0 0\n1 0 -inf\n0 1 0\n", 3, "3 0 1 2\n", 1),
       "vertex 1 (line 11): coordinate z is -inf, not a finite number"},
      {"coordinate_beyond_float", AsciiMesh("0 0 0\n1e39 0 0\n0 1 0\n", 3, "3 0 1 2\n", 1),
       "vertex 1 (line 11): property 'x' is '1e39', outside the range of float"},
      {"coordinate_not_a_number", AsciiMesh("0 0 0\n1 abc 0\n0 1 0\n", 3, "3 0 1 2\n", 1),
       "vertex 1 (line 11): property 'y' is 'abc', not a number"},
      {"count_not_an_integer", AsciiMesh(tri, 3, "3.0 0 1 2\n", 1),
       "face 0 (line 13): property 'vertex_indices' is '3.0', not an integer"},
      {"count_beyond_its_type", AsciiMesh(tri, 3, "300 0 1 2\n", 1),
       "face 0 (line 13): property 'vertex_indices' is '300', outside the range of its type"},
      {"ends_inside_an_element", AsciiMesh("1000000.0 2000000.0 3000000.0\n", 3, "", 1),
       "vertex 1 (line 11): the file ends inside it"},
      {"binary_ends_inside_an_element",
       flags_header + std::string(36, '\0') + "\x03" + std::string(12, '\0'),
       "face 0 (byte " + std::to_string(flags_header.size() + 49) + "): the file ends inside it"},
      {"no_face_element", "ply\nformat ascii 1.0\nelement vertex 3\n" + xyz + "end_header\n" + tri,
       "contains no triangles (it has no face element)"},
      {"only_lines_and_points", AsciiMesh(tri, 3, "2 0 1\n1 2\n", 2), "contains no triangles"},
  };
}

class PlyRefusalTest : public ::testing::TestWithParam<Refusal> {};

TEST_P(PlyRefusalTest, IsOneLineNamingTheFileAndTheFault) {
  const std::string message = ErrorOf(GetParam().bytes);
  EXPECT_THAT(message, HasSubstr("mesh '" + kFile + "': "));
  EXPECT_THAT(message, HasSubstr(GetParam().message));
  EXPECT_THAT(message, Not(HasSubstr("\n")));
}

INSTANTIATE_TEST_SUITE_P(PlyReader, PlyRefusalTest, ::testing::ValuesIn(Refusals()),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(PlyReader, ScaleMustBePositiveAndFinite) {
  EXPECT_THAT(ErrorOf(AsciiPyramid(), 0.0), HasSubstr("scale must be a positive finite number"));
  EXPECT_THAT(ErrorOf(AsciiPyramid(), std::nan("")), HasSubstr("scale must be a positive finite number"));
}

TEST(PlyReader, TheHangingFileOfTheIssueIsRefusedAtOnce) {
  const auto start = std::chrono::steady_clock::now();
  const std::string message = ErrorOf(testing::HangingPlyBytes());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_THAT(message, HasSubstr("mesh '" + kFile + "': line 4: expected comment, element, property or end_header"));
  EXPECT_THAT(message, Not(HasSubstr("\n")));
  EXPECT_LT(seconds, 1.0);
}

TEST(PlyReader, LooksLikePlyByTheFirstLine) {
  EXPECT_TRUE(LooksLikePly("ply\nformat ascii 1.0\n"));
  EXPECT_TRUE(LooksLikePly("ply\r\n"));
  EXPECT_TRUE(LooksLikePly("ply"));
  EXPECT_FALSE(LooksLikePly("plyx\n"));
  EXPECT_FALSE(LooksLikePly("o cube\nv 0 0 0\n"));
  EXPECT_FALSE(LooksLikePly(""));
}

// A quick fuzz in the unit tests: damaged copies of valid files (bytes
// flipped, inserted, deleted, the file cut) are read or refused with a
// MeshError, nothing else, and fast.
TEST(PlyReader, DamagedFilesAreReadOrRefusedWithAMeshError) {
  const std::vector<std::string> originals = {AsciiPyramid(), AsciiPyramid("\r\n"), BinaryPyramid(false),
                                              BinaryPyramid(true)};
  std::mt19937 generator(5);
  const auto start = std::chrono::steady_clock::now();
  int refused = 0, read = 0;
  for (int round = 0; round < 4000; ++round) {
    std::string bytes = originals[static_cast<std::size_t>(round) % originals.size()];
    const int damages = 1 + static_cast<int>(generator() % 4);
    for (int d = 0; d < damages && !bytes.empty(); ++d) {
      const std::size_t at = generator() % bytes.size();
      switch (generator() % 5) {
        case 0: bytes[at] = static_cast<char>(generator()); break;
        case 1: bytes.insert(at, 1, static_cast<char>(generator())); break;
        case 2: bytes.erase(at, 1); break;
        case 3: bytes.resize(at); break;
        default: bytes[at] = "0123456789 \n-e."[generator() % 15]; break;
      }
    }
    try {
      (void)ParsePly(bytes, kFile, 0.001);
      ++read;
    } catch (const MeshError& error) {
      ++refused;
      ASSERT_THAT(std::string(error.what()), Not(HasSubstr("\n"))) << "round " << round;
    }
  }
  EXPECT_GT(refused, 0);
  EXPECT_GT(read, 0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 20.0);
}

}  // namespace
}  // namespace motive
