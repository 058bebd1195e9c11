#include "render/mesh_io.h"

#include "render/ply_reader.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <new>
#include <optional>
#include <sstream>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

namespace motive {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// AddressSanitizer (and its kin) reserve terabytes of shadow address space at
// start: under RLIMIT_AS the child could not allocate at all.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kUnderSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
constexpr bool kUnderSanitizer = true;
#else
constexpr bool kUnderSanitizer = false;
#endif
#else
constexpr bool kUnderSanitizer = false;
#endif

std::string Mebibytes(std::uint64_t bytes) {
  std::ostringstream text;
  text << std::fixed << std::setprecision(bytes % (1 << 20) == 0 ? 0 : 1)
       << static_cast<double>(bytes) / static_cast<double>(1 << 20) << " MiB";
  return text.str();
}

std::string Seconds(double seconds) {
  std::ostringstream text;
  text << seconds;
  return text.str() + " s";
}

// Refuses what is no mesh file before anything opens it: a missing path, a
// folder, a FIFO or device (reading one may block forever or never end), a
// file larger than kMaxMeshFileBytes.
void CheckMeshFile(const std::string& path) {
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (status.type() == fs::file_type::not_found) ThrowMeshError(path, "no such file");
  if (error) ThrowMeshError(path, "cannot be read: " + error.message());
  if (fs::is_directory(status)) ThrowMeshError(path, "is a directory, not a mesh file");
  if (!fs::is_regular_file(status)) ThrowMeshError(path, "is not a regular file");
  const std::uintmax_t size = fs::file_size(path, error);
  if (error) ThrowMeshError(path, "cannot be read: " + error.message());
  if (size > kMaxMeshFileBytes)
    ThrowMeshError(path, "is " + Mebibytes(size) + ", larger than the " + Mebibytes(kMaxMeshFileBytes) +
                             " a mesh file may be");
}

// The whole file (CheckMeshFile first), refused should it have grown past
// the cap meanwhile.
std::string ReadMeshFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowMeshError(path, "cannot be opened for reading");
  std::string bytes;
  std::error_code error;
  bytes.reserve(static_cast<std::size_t>(std::min<std::uintmax_t>(fs::file_size(path, error), kMaxMeshFileBytes)));
  std::vector<char> buffer(1 << 16);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    bytes.append(buffer.data(), static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > kMaxMeshFileBytes)
      ThrowMeshError(path, "grew larger than the " + Mebibytes(kMaxMeshFileBytes) + " a mesh file may be");
  }
  if (in.bad()) ThrowMeshError(path, "cannot be read");
  return bytes;
}

// The first bytes of the file, enough for its first line to say "ply".
std::string ReadFileStart(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowMeshError(path, "cannot be opened for reading");
  std::string start(16, '\0');
  in.read(start.data(), static_cast<std::streamsize>(start.size()));
  start.resize(static_cast<std::size_t>(in.gcount()));
  return start;
}

bool HasPlyExtension(const std::string& path) {
  std::string extension = fs::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension == ".ply";
}

// ---------------------------------------------------------------------------
// assimp, in the child process.

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d result;
  result << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return result;
}

// Appends every mesh the scene's nodes refer to, in the frame of the scene
// root, so multi-part files (OBJ groups, glTF nodes) come out as one
// object-frame mesh. The reason when the scene is inconsistent, else "".
std::string AppendScene(const aiScene& scene, double scale, TriangleMesh& out) {
  std::vector<std::pair<const aiNode*, Eigen::Matrix4d>> pending = {{scene.mRootNode, Eigen::Matrix4d::Identity()}};
  while (!pending.empty()) {  // depth first, children in order, as recursion would
    const auto [node, X_RootParent] = pending.back();
    pending.pop_back();
    const Eigen::Matrix4d X_RootNode = X_RootParent * ToEigen(node->mTransformation);
    for (unsigned int k = 0; k < node->mNumMeshes; ++k) {
      if (node->mMeshes[k] >= scene.mNumMeshes) return "assimp returned a node with mesh " + std::to_string(node->mMeshes[k]) + " of " + std::to_string(scene.mNumMeshes);
      const aiMesh& mesh = *scene.mMeshes[node->mMeshes[k]];
      if (out.vertices.size() + mesh.mNumVertices > kMaxMeshVertices)
        return "has more than the " + std::to_string(kMaxMeshVertices) + " vertices a mesh may have";
      const int first_vertex = static_cast<int>(out.vertices.size());
      for (unsigned int v = 0; v < mesh.mNumVertices; ++v) {
        const aiVector3D& p = mesh.mVertices[v];
        const Eigen::Vector4d p_Root = X_RootNode * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
        out.vertices.push_back(scale * p_Root.head<3>());
      }
      for (unsigned int f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        // Points and lines survive triangulation; they have no surface.
        if (face.mNumIndices != 3) continue;
        for (int c = 0; c < 3; ++c)
          if (face.mIndices[c] >= mesh.mNumVertices)
            return "assimp returned a face with vertex " + std::to_string(face.mIndices[c]) + " of " +
                   std::to_string(mesh.mNumVertices);
        if (out.triangles.size() == kMaxMeshTriangles)
          return "has more than the " + std::to_string(kMaxMeshTriangles) + " triangles a mesh may have";
        out.triangles.emplace_back(first_vertex + static_cast<int>(face.mIndices[0]),
                                   first_vertex + static_cast<int>(face.mIndices[1]),
                                   first_vertex + static_cast<int>(face.mIndices[2]));
      }
    }
    for (unsigned int c = node->mNumChildren; c-- > 0;) pending.emplace_back(node->mChildren[c], X_RootNode);
  }
  return "";
}

std::string OutOfMemory(const MeshLoadLimits& limits) {
  if (kUnderSanitizer || limits.memory_bytes == 0) return "assimp ran out of memory reading it";
  return "assimp ran out of memory reading it (its limit is " + Mebibytes(limits.memory_bytes) + ")";
}

// Reads `path` with assimp in this process into `mesh`: the reason it failed,
// or "" on success.
std::string ReadWithAssimp(const std::string& path, double scale, const MeshLoadLimits& limits, TriangleMesh& mesh) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    const std::string reason = importer.GetErrorString();
    // assimp catches the std::bad_alloc of the memory limit and reports it.
    if (reason.find("bad_alloc") != std::string::npos) return OutOfMemory(limits);
    return "assimp cannot read it: " + (reason.empty() ? std::string("incomplete scene") : reason);
  }
  const std::string inconsistent = AppendScene(*scene, scale, mesh);
  if (!inconsistent.empty()) return inconsistent;
  if (mesh.triangles.empty()) return "contains no triangles";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!mesh.vertices[i].allFinite()) {
      std::ostringstream message;
      message << "vertex " << i << " has a non-finite coordinate (" << mesh.vertices[i].transpose() << ")";
      return message.str();
    }
  }
  return "";
}

// What the child sends back through its pipe, in this machine's byte order:
//   'M', uint64 V, uint64 T, V × 3 float64 (x y z), T × 3 int32 (i j k),
//        V <= kMaxMeshVertices and T <= kMaxMeshTriangles;
//   'E', uint32 N, N bytes: why the file does not load.
constexpr char kMeshTag = 'M';
constexpr char kErrorTag = 'E';
constexpr std::size_t kMeshHeaderBytes = 1 + 2 * sizeof(std::uint64_t);
constexpr std::size_t kMaxReasonBytes = 4096;
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "vertices are sent as they lie in memory");
static_assert(sizeof(Eigen::Vector3i) == 3 * sizeof(std::int32_t), "triangles are sent as they lie in memory");

bool WriteAll(int fd, const void* data, std::size_t size) {
  const char* bytes = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t written = ::write(fd, bytes, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return false;
    bytes += written;
    size -= static_cast<std::size_t>(written);
  }
  return true;
}

// The child: limits itself, reads the file with assimp, sends the result and
// exits without running the parent's atexit handlers or destructors.
[[noreturn]] void RunAssimpChild(const std::string& path, double scale, const MeshLoadLimits& limits,
                                 pid_t parent, std::uint64_t address_space_bytes, int fd) {
  // An orphan must not spin on a hostile file forever: the child dies with
  // its parent, and at the latest when its CPU time passes the limit (the
  // parent's wall-clock deadline always comes first).
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(1);
  const auto cpu_seconds = static_cast<rlim_t>(std::min(std::ceil(limits.seconds), 1e6)) + 1;
  const rlimit cpu = {cpu_seconds, cpu_seconds + 1};
  ::setrlimit(RLIMIT_CPU, &cpu);
  // Nothing of the child reaches the terminal, and a crash leaves no core file.
  const int null_fd = ::open("/dev/null", O_RDWR);
  if (null_fd >= 0) {
    for (int standard = 0; standard <= 2; ++standard) ::dup2(null_fd, standard);
    if (null_fd > 2) ::close(null_fd);
  }
  const rlimit no_core = {0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
  if (!kUnderSanitizer && limits.memory_bytes > 0 && address_space_bytes > 0) {
    rlimit address_space{};
    if (::getrlimit(RLIMIT_AS, &address_space) == 0) {
      const std::uint64_t total = address_space_bytes > std::numeric_limits<std::uint64_t>::max() - limits.memory_bytes
                                      ? std::numeric_limits<std::uint64_t>::max()
                                      : address_space_bytes + limits.memory_bytes;
      rlim_t wanted = static_cast<rlim_t>(total);
      if (address_space.rlim_max != RLIM_INFINITY && wanted > address_space.rlim_max) wanted = address_space.rlim_max;
      address_space.rlim_cur = wanted;
      ::setrlimit(RLIMIT_AS, &address_space);
    }
  }

  std::string reason;
  TriangleMesh mesh;
  try {
    reason = ReadWithAssimp(path, scale, limits, mesh);
  } catch (const std::bad_alloc&) {
    reason = OutOfMemory(limits);
  } catch (const std::exception& e) {
    reason = std::string("assimp failed reading it: ") + e.what();
  } catch (...) {
    reason = "assimp failed reading it (an exception of unknown type)";
  }
  bool sent = false;
  if (reason.empty()) {
    const std::uint64_t counts[2] = {mesh.vertices.size(), mesh.triangles.size()};
    sent = WriteAll(fd, &kMeshTag, 1) && WriteAll(fd, counts, sizeof(counts)) &&
           WriteAll(fd, mesh.vertices.data(), mesh.vertices.size() * sizeof(Eigen::Vector3d)) &&
           WriteAll(fd, mesh.triangles.data(), mesh.triangles.size() * sizeof(Eigen::Vector3i));
  } else {
    if (reason.size() > kMaxReasonBytes) reason.resize(kMaxReasonBytes);
    const auto size = static_cast<std::uint32_t>(reason.size());
    sent = WriteAll(fd, &kErrorTag, 1) && WriteAll(fd, &size, sizeof(size)) && WriteAll(fd, reason.data(), size);
  }
  ::_exit(sent ? 0 : 1);
}

// ---------------------------------------------------------------------------
// The parent.

// This process's mapped address space (VmSize), 0 when /proc does not say.
std::uint64_t CurrentAddressSpaceBytes() {
  std::ifstream statm("/proc/self/statm");
  std::uint64_t pages = 0;
  if (!(statm >> pages)) return 0;
  const long page_size = ::sysconf(_SC_PAGESIZE);
  return page_size > 0 ? pages * static_cast<std::uint64_t>(page_size) : 0;
}

// The child and the read end of its pipe; killed and reaped however the
// parent leaves (an exception included), so no child outlives LoadMesh.
class AssimpChild {
 public:
  AssimpChild(pid_t pid, int fd) : pid_(pid), fd_(fd) {}
  AssimpChild(const AssimpChild&) = delete;
  AssimpChild& operator=(const AssimpChild&) = delete;
  ~AssimpChild() {
    CloseFd();
    if (!reaped_) Kill();
  }

  int fd() const { return fd_; }
  void CloseFd() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  /// Waits for the child to exit until `deadline`: its wait status, or none
  /// when it is still running then. When SIGCHLD is ignored the system reaps
  /// it and its status is lost; it counts as a normal exit (what it sent is
  /// checked anyway).
  std::optional<int> WaitUntil(Clock::time_point deadline) {
    for (;;) {
      int status = 0;
      const pid_t done = ::waitpid(pid_, &status, WNOHANG);
      if (done == pid_ || (done < 0 && errno == ECHILD)) {
        reaped_ = true;
        return done == pid_ ? status : 0;
      }
      if (done < 0 && errno != EINTR) return std::nullopt;
      if (Clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }

  /// SIGKILL (a zombie keeps its pid until reaped, so this never hits
  /// another process) and reaps it.
  void Kill() {
    ::kill(pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    reaped_ = true;
  }

 private:
  pid_t pid_;
  int fd_;
  bool reaped_ = false;
};

enum class Received { kAll, kTimedOut, kTooMuch, kFailed };

// Reads the pipe until the child closes it, `deadline` passes or more than
// `max_bytes` arrive.
Received ReceiveAll(int fd, Clock::time_point deadline, std::uint64_t max_bytes, std::string& data) {
  std::vector<char> buffer(1 << 16);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) return Received::kTimedOut;
    pollfd readable = {fd, POLLIN, 0};
    const int ready = ::poll(&readable, 1, static_cast<int>(std::min<long long>(left, 1000)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) return Received::kFailed;
    if (ready == 0) continue;
    const ssize_t got = ::read(fd, buffer.data(), buffer.size());
    if (got < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (got < 0) return Received::kFailed;
    if (got == 0) return Received::kAll;
    if (data.size() + static_cast<std::size_t>(got) > max_bytes) return Received::kTooMuch;
    data.append(buffer.data(), static_cast<std::size_t>(got));
  }
}

// The mesh (or the error) the child sent, every size and index checked.
TriangleMesh DecodeResult(const std::string& path, std::string_view data) {
  const auto malformed = [&](const std::string& what) {
    ThrowMeshError(path, "the process reading it with assimp sent a malformed result (" + what + ")");
  };
  if (data.empty()) malformed("nothing");
  if (data[0] == kErrorTag) {
    std::uint32_t size = 0;
    if (data.size() < 1 + sizeof(size)) malformed("a truncated error");
    std::memcpy(&size, data.data() + 1, sizeof(size));
    if (size > kMaxReasonBytes || data.size() != 1 + sizeof(size) + size) malformed("an error of the wrong size");
    ThrowMeshError(path, PrintableExcerpt(data.substr(1 + sizeof(size)), 300));
  }
  if (data[0] != kMeshTag) malformed("an unknown tag");
  if (data.size() < kMeshHeaderBytes) malformed("a truncated header");
  std::uint64_t counts[2] = {0, 0};
  std::memcpy(counts, data.data() + 1, sizeof(counts));
  if (counts[0] > kMaxMeshVertices || counts[1] > kMaxMeshTriangles) malformed("counts beyond a mesh's");
  const std::uint64_t expected = kMeshHeaderBytes + counts[0] * 3 * sizeof(double) + counts[1] * 3 * sizeof(std::int32_t);
  if (data.size() != expected)
    malformed(std::to_string(data.size()) + " bytes for " + std::to_string(counts[0]) + " vertices and " +
              std::to_string(counts[1]) + " triangles");

  TriangleMesh mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(counts[0]));  // the bytes are there: checked
  mesh.triangles.reserve(static_cast<std::size_t>(counts[1]));
  const char* cursor = data.data() + kMeshHeaderBytes;
  for (std::uint64_t v = 0; v < counts[0]; ++v, cursor += 3 * sizeof(double)) {
    double xyz[3];
    std::memcpy(xyz, cursor, sizeof(xyz));
    mesh.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
    if (!mesh.vertices.back().allFinite()) malformed("a non-finite vertex");
  }
  for (std::uint64_t t = 0; t < counts[1]; ++t, cursor += 3 * sizeof(std::int32_t)) {
    std::int32_t ijk[3];
    std::memcpy(ijk, cursor, sizeof(ijk));
    for (const std::int32_t index : ijk)
      if (index < 0 || static_cast<std::uint64_t>(index) >= counts[0]) malformed("a vertex index out of range");
    mesh.triangles.emplace_back(ijk[0], ijk[1], ijk[2]);
  }
  if (mesh.triangles.empty()) ThrowMeshError(path, "contains no triangles");
  return mesh;
}

}  // namespace

bool AssimpMemoryLimitApplies() { return !kUnderSanitizer; }

TriangleMesh LoadMeshWithAssimp(const std::string& path, double scale, const MeshLoadLimits& limits) {
  CheckMeshFile(path);
  if (!std::isfinite(scale) || scale <= 0.0) ThrowMeshError(path, "scale must be a positive finite number");
  if (!std::isfinite(limits.seconds) || limits.seconds <= 0.0)
    ThrowMeshError(path, "the time limit for reading it must be a positive number of seconds");

  const double seconds = std::min(limits.seconds, 1e6);  // a deadline the clock can hold
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  const std::uint64_t address_space_bytes = CurrentAddressSpaceBytes();
  const pid_t parent = ::getpid();
  int fds[2];
  // Close-on-exec: a child another thread starts meanwhile must not hold the
  // write end open, or the end of the data would never come.
  if (::pipe2(fds, O_CLOEXEC) != 0)
    ThrowMeshError(path, std::string("cannot start a process to read it with assimp (pipe: ") + std::strerror(errno) + ")");
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int error = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    ThrowMeshError(path, std::string("cannot start a process to read it with assimp (fork: ") + std::strerror(error) + ")");
  }
  if (pid == 0) {
    ::close(fds[0]);
    RunAssimpChild(path, scale, limits, parent, address_space_bytes, fds[1]);
  }
  ::close(fds[1]);
  AssimpChild child(pid, fds[0]);

  const std::uint64_t max_bytes = kMeshHeaderBytes + kMaxMeshVertices * sizeof(Eigen::Vector3d) +
                                  kMaxMeshTriangles * sizeof(Eigen::Vector3i);
  std::string data;
  const Received received = ReceiveAll(child.fd(), deadline, max_bytes, data);
  child.CloseFd();
  const std::string timed_out = "assimp did not finish reading it within " + Seconds(limits.seconds);
  if (received == Received::kTimedOut) ThrowMeshError(path, timed_out);  // ~AssimpChild kills it
  if (received == Received::kTooMuch)
    ThrowMeshError(path, "the process reading it with assimp sent more than " + Mebibytes(max_bytes));
  if (received == Received::kFailed) ThrowMeshError(path, "cannot read what the process reading it with assimp sent");

  const std::optional<int> status = child.WaitUntil(deadline);
  if (!status) ThrowMeshError(path, timed_out);
  if (WIFSIGNALED(*status))
    ThrowMeshError(path, "assimp crashed reading it (signal " + std::to_string(WTERMSIG(*status)) + ")");
  if (!WIFEXITED(*status) || WEXITSTATUS(*status) != 0)
    ThrowMeshError(path, "the process reading it with assimp exited with status " +
                             std::to_string(WIFEXITED(*status) ? WEXITSTATUS(*status) : -1));
  return DecodeResult(path, data);
}

TriangleMesh LoadMesh(const std::string& path, double scale) {
  CheckMeshFile(path);
  if (!std::isfinite(scale) || scale <= 0.0) ThrowMeshError(path, "scale must be a positive finite number");
  // A file named .ply is always ours to read: garbage in it is refused here
  // rather than handed to whichever assimp reader claims it.
  if (HasPlyExtension(path) || LooksLikePly(ReadFileStart(path))) return ParsePly(ReadMeshFile(path), path, scale);
  return LoadMeshWithAssimp(path, scale);
}

std::string PlyMeshText(const TriangleMesh& mesh, double scale, const std::string& name) {
  const int num_vertices = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= num_vertices)
        ThrowMeshError(name, "cannot write: a triangle refers to vertex " + std::to_string(t[k]) + " of " +
                                 std::to_string(num_vertices));
  std::ostringstream text;
  text << "ply\nformat ascii 1.0\ncomment written by motive\n"
       << "element vertex " << mesh.vertices.size() << "\n"
       << "property float x\nproperty float y\nproperty float z\n"
       << "element face " << mesh.triangles.size() << "\n"
       << "property list uchar int vertex_indices\nend_header\n";
  // Enough digits that a float reader gets the nearest float back.
  text << std::setprecision(std::numeric_limits<float>::max_digits10);
  for (const auto& v : mesh.vertices) text << scale * v.x() << ' ' << scale * v.y() << ' ' << scale * v.z() << '\n';
  for (const auto& t : mesh.triangles) text << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  return text.str();
}

void WritePlyMesh(const std::string& path, const TriangleMesh& mesh, double scale) {
  const std::string text = PlyMeshText(mesh, scale, path);
  std::ofstream file(path);
  if (!file) ThrowMeshError(path, "cannot open for writing");
  file << text;
  file.flush();
  if (!file) ThrowMeshError(path, "write failed");
}

}  // namespace motive
