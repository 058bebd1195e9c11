#include "render/mesh_io.h"

#include "common/hostile_ply.h"
#include "render/ply_reader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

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
    std::ofstream(PathOf(name), std::ios::binary) << text;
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
    // A .ply is ours to read, whatever it holds.
    EXPECT_THAT(error.what(), HasSubstr("mesh '" + path + "': not a PLY file: its first line is "
                                        "'this is not a mesh \\x01\\x02\\x03 at all', not 'ply'"));
  }
}

TEST_F(MeshIoTest, GarbageObjErrorNamesTheFile) {
  const std::string path = WriteText("garbage.obj", "this is not a mesh \x01\x02\x03 at all\n");
  try {
    LoadMesh(path);
    FAIL() << "LoadMesh accepted garbage";
  } catch (const MeshError& error) {
    // assimp's OBJ reader finds no faces in it.
    EXPECT_EQ(std::string(error.what()), "mesh '" + path + "': contains no triangles");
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

// The hostile-mesh issue: its file made `motive import` spin forever inside
// assimp's PLY reader. LoadMesh reads a PLY with its own reader, which
// refuses the file at once ...
TEST_F(MeshIoTest, TheIssuesHangingPlyIsRefusedAtOnce) {
  const std::string path = WriteText("hanging.ply", testing::HangingPlyBytes());
  const auto start = std::chrono::steady_clock::now();
  try {
    LoadMesh(path);
    FAIL() << "LoadMesh accepted the hanging file";
  } catch (const MeshError& error) {
    EXPECT_THAT(error.what(), HasSubstr("mesh '" + path + "': line 4: expected comment, element, property or end_header"));
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

// ... and assimp, which does hang on it, now runs in a child process that is
// killed when its time is up.
TEST_F(MeshIoTest, TheIssuesHangingPlyThroughAssimpEndsAtTheTimeLimit) {
  const std::string path = WriteText("hanging.ply", testing::HangingPlyBytes());
  const auto start = std::chrono::steady_clock::now();
  try {
    LoadMeshWithAssimp(path, 0.001, MeshLoadLimits{2.0, kAssimpMemoryLimitBytes});
    FAIL() << "assimp read the hanging file";
  } catch (const MeshError& error) {
    EXPECT_EQ(std::string(error.what()), "mesh '" + path + "': assimp did not finish reading it within 2 s");
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_GE(seconds, 1.9);
  EXPECT_LT(seconds, 6.0);
  // The child was killed and reaped: this process has none left.
  errno = 0;
  EXPECT_EQ(::waitpid(-1, nullptr, WNOHANG), -1);
  EXPECT_EQ(errno, ECHILD);
}

TEST_F(MeshIoTest, ObjThroughTheAssimpSandboxLoadsWhatAssimpGaveInProcess) {
  // The vertices and triangles LoadMesh returned when it ran assimp in
  // process (before the sandbox), for ObjWithSeveralPartsLoadsAsOneMeshWithScale's file.
  const std::string path = WriteText("parts.obj",
                                     "o first\n"
                                     "v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\nf 1 2 3 4\n"
                                     "o second\n"
                                     "v 0 0 50\nv 10 0 50\nv 10 10 50\nf 5 6 7\n");
  const TriangleMesh mesh = LoadMeshWithAssimp(path, 0.001);
  EXPECT_EQ(mesh.vertices, (std::vector<Eigen::Vector3d>{{0, 0, 0},
                                                         {0.01, 0, 0},
                                                         {0.01, 0.01, 0},
                                                         {0, 0.01, 0},
                                                         {0, 0, 0.05},
                                                         {0.01, 0, 0.05},
                                                         {0.01, 0.01, 0.05}}));
  EXPECT_EQ(mesh.triangles, (std::vector<Eigen::Vector3i>{{0, 1, 2}, {0, 2, 3}, {4, 5, 6}}));
  // LoadMesh sends an OBJ the same way.
  const TriangleMesh loaded = LoadMesh(path, 0.001);
  EXPECT_EQ(loaded.vertices, mesh.vertices);
  EXPECT_EQ(loaded.triangles, mesh.triangles);
}

TEST_F(MeshIoTest, PlyContentIsReadByOurReaderWhateverTheFileIsNamed) {
  // Faces before vertices: assimp refuses that ("Vertices should be declared
  // before faces"), ParsePly reads it.
  const std::string path = WriteText("object.mesh",
                                     "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
                                     "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                     "end_header\n3 0 1 2\n0 0 0\n1000 0 0\n0 1000 0\n");
  const TriangleMesh mesh = LoadMesh(path, 0.001);
  ASSERT_EQ(mesh.triangles.size(), 1u);
  EXPECT_EQ(mesh.vertices[1], Eigen::Vector3d(1, 0, 0));
}

TEST_F(MeshIoTest, AFifoIsRefusedWithoutReadingIt) {
  const std::string path = PathOf("fifo.ply");
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  EXPECT_THROW(
      {
        try {
          LoadMesh(path);
        } catch (const MeshError& error) {
          EXPECT_EQ(std::string(error.what()), "mesh '" + path + "': is not a regular file");
          throw;
        }
      },
      MeshError);
}

TEST_F(MeshIoTest, AFileLargerThanTheCapIsRefusedBeforeItIsRead) {
  for (const char* name : {"huge.ply", "huge.obj"}) {
    const std::string path = WriteText(name, "ply\n");
    fs::resize_file(path, kMaxMeshFileBytes + 1);  // sparse: no disk used
    try {
      LoadMesh(path);
      FAIL() << "LoadMesh read " << name;
    } catch (const MeshError& error) {
      EXPECT_EQ(std::string(error.what()),
                "mesh '" + path + "': is 256.0 MiB, larger than the 256 MiB a mesh file may be");
    }
  }
}

TEST_F(MeshIoTest, AssimpBeyondItsMemoryLimitIsAnError) {
  if (!AssimpMemoryLimitApplies()) GTEST_SKIP() << "no memory limit under the sanitizers";
  std::ostringstream obj;
  for (int i = 0; i < 20000; ++i) obj << "v " << i << " " << i % 7 << " " << i % 13 << "\n";
  for (int i = 1; i + 2 <= 20000; ++i) obj << "f " << i << " " << i + 1 << " " << i + 2 << "\n";
  const std::string path = WriteText("big.obj", obj.str());
  try {
    LoadMeshWithAssimp(path, 0.001, MeshLoadLimits{20.0, 1 << 20});
    FAIL() << "assimp read it within 1 MiB";
  } catch (const MeshError& error) {
    EXPECT_EQ(std::string(error.what()), "mesh '" + path + "': assimp ran out of memory reading it (its limit is 1 MiB)");
  }
  EXPECT_EQ(LoadMeshWithAssimp(path, 0.001).triangles.size(), 19998u);  // with the default limit it loads
}

TEST_F(MeshIoTest, WriteToUnwritablePathThrows) {
  EXPECT_THROW(WritePlyMesh(PathOf("no_such_dir/object.ply"), IrregularMesh()), MeshError);
}

}  // namespace
}  // namespace motive
