#include "render/mesh_io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>

namespace motive {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class MeshIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    directory_ = fs::temp_directory_path() /
                 ("motive_mesh_io_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(directory_);
  }
  void TearDown() override { fs::remove_all(directory_); }

  std::string PathOf(const std::string& name) const { return (directory_ / name).string(); }
  std::string WriteText(const std::string& name, const std::string& text) const {
    std::ofstream(PathOf(name)) << text;
    return PathOf(name);
  }

  fs::path directory_;
};

// Distinct, irregular vertices in metres (a few centimetres, like a YCB object).
TriangleMesh IrregularMesh() {
  std::mt19937_64 generator(7);
  std::uniform_real_distribution<double> coordinate(-0.12, 0.12);
  TriangleMesh mesh;
  for (int i = 0; i < 40; ++i)
    mesh.vertices.emplace_back(coordinate(generator), coordinate(generator), coordinate(generator));
  for (int i = 0; i + 2 < 40; ++i) mesh.triangles.emplace_back(i, i + 1, i + 2);
  return mesh;
}

TEST_F(MeshIoTest, PlyWrittenInMillimetresReadsBackInMetres) {
  const TriangleMesh original = IrregularMesh();
  const std::string path = PathOf("object.ply");
  WritePlyMesh(path, original, 1000.0);
  const TriangleMesh loaded = LoadMesh(path, 0.001);

  ASSERT_EQ(loaded.triangles.size(), original.triangles.size());
  EXPECT_EQ(loaded.vertices.size(), original.vertices.size());
  // assimp may renumber vertices; the triangles' corners must not move.
  for (std::size_t t = 0; t < original.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d expected = original.vertices[original.triangles[t][k]];
      const Eigen::Vector3d actual = loaded.vertices[loaded.triangles[t][k]];
      EXPECT_LT((expected - actual).norm(), 1e-6) << "triangle " << t << " corner " << k;
    }
}

TEST_F(MeshIoTest, WrittenFileIsAsciiPlyWithVertexAndFaceElements) {
  WritePlyMesh(PathOf("object.ply"), IrregularMesh(), 1000.0);
  std::ifstream file(PathOf("object.ply"));
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.rfind("ply\nformat ascii 1.0\n", 0), 0u);
  EXPECT_THAT(text, HasSubstr("element vertex 40\n"));
  EXPECT_THAT(text, HasSubstr("element face 38\n"));
}

TEST_F(MeshIoTest, ObjWithSeveralPartsLoadsAsOneMeshWithScale) {
  // Two separate quads: triangulated, and both kept.
  const std::string path = WriteText("parts.obj",
                                     "o first\n"
                                     "v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\nf 1 2 3 4\n"
                                     "o second\n"
                                     "v 0 0 50\nv 10 0 50\nv 10 10 50\nf 5 6 7\n");
  const TriangleMesh mesh = LoadMesh(path, 0.001);
  EXPECT_EQ(mesh.triangles.size(), 3u);
  const Eigen::AlignedBox3d bounds = mesh.Bounds();
  EXPECT_NEAR(bounds.max().x(), 0.010, 1e-9);
  EXPECT_NEAR(bounds.max().z(), 0.050, 1e-9);
  EXPECT_NEAR(bounds.min().z(), 0.0, 1e-9);
}

TEST_F(MeshIoTest, MissingFileErrorNamesTheFile) {
  const std::string path = PathOf("does_not_exist.ply");
  try {
    LoadMesh(path);
    FAIL() << "LoadMesh accepted a missing file";
  } catch (const MeshError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path));
    EXPECT_THAT(error.what(), HasSubstr("no such file"));
  }
}

TEST_F(MeshIoTest, GarbageFileErrorNamesTheFile) {
  const std::string path = WriteText("garbage.ply", "this is not a mesh \x01\x02\x03 at all\n");
  try {
    LoadMesh(path);
    FAIL() << "LoadMesh accepted garbage";
  } catch (const MeshError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path));
  }
}

TEST_F(MeshIoTest, MeshWithoutTrianglesIsRejected) {
  const std::string path = WriteText("points.ply",
                                     "ply\nformat ascii 1.0\nelement vertex 3\n"
                                     "property float x\nproperty float y\nproperty float z\n"
                                     "end_header\n0 0 0\n1 0 0\n0 1 0\n");
  try {
    LoadMesh(path);
    FAIL() << "LoadMesh accepted a mesh without triangles";
  } catch (const MeshError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path));
  }
}

TEST_F(MeshIoTest, NonFiniteCoordinatesAreRejected) {
  const std::string path = WriteText("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  try {
    LoadMesh(path);
    FAIL() << "LoadMesh accepted a NaN vertex";
  } catch (const MeshError& error) {
    EXPECT_THAT(error.what(), HasSubstr(path));
    EXPECT_THAT(error.what(), HasSubstr("non-finite"));
  }
}

TEST_F(MeshIoTest, WriteToUnwritablePathThrows) {
  EXPECT_THROW(WritePlyMesh(PathOf("no_such_dir/object.ply"), IrregularMesh()), MeshError);
}

}  // namespace
}  // namespace motive
