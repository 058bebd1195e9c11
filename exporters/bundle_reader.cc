#include "exporters/bundle_reader.h"

#include "exporters/png_io.h"
#include "exporters/sha256.h"
#include "exporters/strict_json.h"
#include "exporters/video_reader.h"
#include "reasoning/atoms.h"
#include "reasoning/polygon2.h"
#include "render/mesh_io.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <unordered_set>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace motive {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// `text` for a one-line message of at most about `max_bytes`: control
/// characters as \xNN, cut ("...") at a character after `max_bytes`. A
/// hostile file (a 50 MB string that does not parse, a key with a newline)
/// must not make a 50 MB message or a second line.
std::string OneLine(const std::string& text, size_t max_bytes) {
  static const char* const kHex = "0123456789ABCDEF";
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    const bool starts_character = (byte & 0xC0) != 0x80;
    // A UTF-8 character is not cut in two; a run of stray continuation bytes is.
    if ((starts_character && out.size() >= max_bytes) || out.size() >= max_bytes + 4) return out + "...";
    if (byte < 0x20 || byte == 0x7f) out += std::string("\\x") + kHex[byte >> 4] + kHex[byte & 0xF];
    else out += c;
  }
  return out;
}

constexpr size_t kMaxMessageBytes = 500;

[[noreturn]] void Fail(const std::string& file, const std::string& what) {
  throw BundleError(OneLine(file + ": " + what, kMaxMessageBytes));
}

/// What a predicate or object name may be made of (atoms.h IsAtomName), for messages.
std::string NameRule(const std::string& named) {
  return "letters, digits, '_', '-' and '.' only (atoms name " + named + ", as in in_storage(cracker_box))";
}

std::string Prefix(const std::string& context) { return context.empty() ? std::string() : context + ": "; }

std::string Quoted(const std::string& text);

// Bounds on what a bundle may say. Beyond them a number is no measurement but
// a typo or an attack (1e300 mm overflows the maths downstream into Inf/NaN
// that the project file would store and every later command trip over).
constexpr double kMaxCoordinateM = 1e4;            ///< |table, region, offset, translation| (10 km)
constexpr double kMaxCoordinateMm = kMaxCoordinateM * 1e3;  ///< the same at the file boundary (BOP: mm)
constexpr double kMinFps = 1e-3;                   ///< one frame in 1000 s
constexpr double kMaxFps = 1e4;                    ///< 10000 frames a second
constexpr double kMaxSeconds = 1e6;                ///< cook_seconds: about 11 days
constexpr double kMaxPixels = 1e7;                 ///< |cam_K entries|, pixels
constexpr int kMaxImageSide = 65536;               ///< image width and height, pixels

/// What is at a path of the bundle, without opening it (a FIFO would block).
enum class Entry { kAbsent, kFile, kFolder, kOther };

/// `path` (named `name` in messages) after following links: kAbsent only when
/// nothing is there, not even a link. A dangling link, a link loop or an entry
/// that cannot be examined is an error naming it, not "absent" (a dangling
/// scene_gt.json must not make the import fall back to poses.csv). kOther
/// (FIFO, socket, device) comes with what it is in `*kind`.
Entry Inspect(const fs::path& path, const std::string& name, std::string* kind = nullptr) {
  std::error_code error;
  const fs::file_status link = fs::symlink_status(path, error);
  if (link.type() == fs::file_type::not_found) return Entry::kAbsent;
  if (error) Fail(name, "cannot be read: " + error.message());
  const fs::file_status target = fs::status(path, error);
  if (target.type() == fs::file_type::not_found && link.type() == fs::file_type::symlink) {
    std::error_code ignored;
    Fail(name, "is a link to " + Quoted(fs::read_symlink(path, ignored).string()) + ", which does not exist");
  }
  if (error) Fail(name, "cannot be read: " + error.message());  // e.g. too many levels of symbolic links
  switch (target.type()) {
    case fs::file_type::regular: return Entry::kFile;
    case fs::file_type::directory: return Entry::kFolder;
    case fs::file_type::fifo: if (kind) *kind = "a FIFO"; break;
    case fs::file_type::socket: if (kind) *kind = "a socket"; break;
    case fs::file_type::block: if (kind) *kind = "a block device"; break;
    case fs::file_type::character: if (kind) *kind = "a character device"; break;
    default: if (kind) *kind = "of an unknown kind"; break;
  }
  return Entry::kOther;
}

/// Inspect for what must be a regular file when present: a folder, a FIFO or
/// a device is an error naming it. (render/mesh_io.cc's CheckMeshFile does
/// the same for meshes; reasoning/, the one module below both, does no I/O.)
Entry InspectFile(const fs::path& path, const std::string& name) {
  std::string kind;
  const Entry entry = Inspect(path, name, &kind);
  if (entry == Entry::kFolder) Fail(name, "is a folder, not a file");
  if (entry == Entry::kOther) Fail(name, "not a regular file (" + kind + ")");
  return entry;
}

/// The whole file. Opened without blocking and checked once more on the open
/// descriptor: a FIFO swapped in after InspectFile must not hang the import.
std::string ReadText(const fs::path& path, const std::string& file) {
  if (InspectFile(path, file) == Entry::kAbsent) Fail(file, "missing");
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) Fail(file, std::string("cannot be read: ") + std::strerror(errno));
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    Fail(file, "not a regular file");
  }
  std::string text;
  // Its size now, so that the text is not copied as it grows (it may still grow or shrink while it is read).
  if (info.st_size > 0) text.reserve(static_cast<size_t>(info.st_size));
  char buffer[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int saved = errno;
      ::close(fd);
      Fail(file, std::string("cannot be read: ") + std::strerror(saved));
    }
    if (n == 0) break;
    text.append(buffer, static_cast<size_t>(n));
  }
  ::close(fd);
  return text;
}

/// Refuses a key that appears twice in one object, wherever it is (nlohmann
/// would keep the last silently: {"fps": -1, "fps": 30}). One hash set of
/// (object, key) for the file: linear in its size, and a million levels of
/// nesting cost a million small stack entries, not a million sets.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const std::string& file) : file_(file) {}
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        CountElement();
        frames_.push_back({true, 0, objects_++, {}});
        break;
      case json::parse_event_t::array_start:
        CountElement();
        frames_.push_back({false, 0, 0, {}});
        break;
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        if (!frames_.empty()) frames_.pop_back();
        break;
      case json::parse_event_t::key: {
        if (frames_.empty() || !frames_.back().object) break;
        std::string key = parsed.get<std::string>();
        if (!seen_.insert(std::to_string(frames_.back().serial) + '\0' + key).second) {
          std::string where;
          for (size_t i = 0; i + 1 < frames_.size(); ++i)
            where += frames_[i].object ? (where.empty() ? "" : ".") + frames_[i].key
                                       : "[" + std::to_string(frames_[i].count - 1) + "]";
          Fail(file_, Prefix(where) + "key " + Quoted(key) + " appears twice (a key may be given once)");
        }
        frames_.back().key = std::move(key);
        break;
      }
      case json::parse_event_t::value:
        CountElement();
        break;
    }
    return true;
  }

 private:
  void CountElement() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().count;
  }
  struct Frame {
    bool object;
    size_t count;  ///< arrays: elements so far
    size_t serial;  ///< objects: which object of the file
    std::string key;  ///< objects: the current key
  };
  const std::string& file_;
  std::vector<Frame> frames_;  ///< the open objects and arrays, outermost first
  size_t objects_ = 0;
  std::unordered_set<std::string> seen_;  ///< "serial\0key" of every key so far: one set, no set per object

};

json ParseJson(const std::string& text, const std::string& file) {
  try {
    return json::parse(text, DuplicateKeyCheck(file));
  } catch (const json::exception& e) {
    std::string what = e.what();
    const auto colon = what.find("] ");  // drop nlohmann's "[json.exception.parse_error.101] "
    if (colon != std::string::npos) what = what.substr(colon + 2);
    // A number too large for a double (Inf) carries no position: find it.
    const auto quote = what.find("number overflow parsing '");
    if (quote != std::string::npos) {
      const std::string token = what.substr(quote + 25, what.find('\'', quote + 25) - quote - 25);
      const auto at = text.find(token);
      if (at != std::string::npos) {
        const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
        const auto line_start = text.rfind('\n', at);
        const auto column = at - (line_start == std::string::npos ? 0 : line_start + 1) + 1;
        what = "number " + OneLine(token, 40) + " is not finite, at line " + std::to_string(line) + ", column " +
               std::to_string(column);
      }
    }
    Fail(file, "JSON does not parse: " + what);
  }
}

const char* TypeName(const json& value) { return value.type_name(); }

/// A number for a message: 6 significant digits (1e+300, 0.001, 640.7).
std::string FormatNumber(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

/// Whether `text` is a number in canonical decimal: digits only, no sign, no
/// leading zero (but "0"), no spaces; at most `max_digits` digits.
bool IsCanonicalDecimal(const std::string& text, size_t max_digits) {
  if (text.empty() || text.size() > max_digits || (text[0] == '0' && text.size() > 1)) return false;
  return std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/// `text` as a JSON string for a one-line message: quoted, control
/// characters escaped, cut after 80 bytes.
std::string Quoted(const std::string& text) {
  constexpr size_t kMax = 80;
  const bool cut = text.size() > kMax;
  const std::string quoted =
      json(cut ? text.substr(0, kMax) : text).dump(-1, ' ', false, json::error_handler_t::replace);
  return cut ? quoted.substr(0, quoted.size() - 1) + "...\"" : quoted;
}

const json& Require(const json& object, const std::string& key, const std::string& file,
                    const std::string& context) {
  if (!object.is_object()) Fail(file, Prefix(context) + "expected an object, found " + TypeName(object));
  const auto it = object.find(key);
  if (it == object.end()) Fail(file, Prefix(context) + "missing required field \"" + key + "\"");
  return *it;
}

double Number(const json& value, const std::string& file, const std::string& what) {
  if (!value.is_number()) Fail(file, what + " must be a number, found " + TypeName(value));
  const double number = value.get<double>();
  if (!std::isfinite(number)) Fail(file, what + " is not finite");
  return number;
}

std::vector<double> Numbers(const json& value, size_t expected, const std::string& file, const std::string& context,
                            const std::string& key) {
  if (!value.is_array())
    Fail(file, Prefix(context) + key + " must be an array of " + std::to_string(expected) + " numbers, found " +
                   TypeName(value));
  if (value.size() != expected)
    Fail(file, Prefix(context) + key + " has " + std::to_string(value.size()) + " numbers, expected " +
                   std::to_string(expected));
  std::vector<double> out;
  out.reserve(expected);
  for (size_t i = 0; i < value.size(); ++i) {
    if (!value[i].is_number())
      Fail(file, Prefix(context) + key + "[" + std::to_string(i) + "] must be a number, found " + TypeName(value[i]));
    const double number = value[i].get<double>();
    if (!std::isfinite(number)) Fail(file, Prefix(context) + key + "[" + std::to_string(i) + "] is not finite");
    out.push_back(number);
  }
  return out;
}

/// `values` (Numbers' result) each within ±`limit` (`unit` for the message).
const std::vector<double>& Bounded(const std::vector<double>& values, double limit, const char* unit,
                                   const std::string& file, const std::string& context, const std::string& key) {
  for (size_t i = 0; i < values.size(); ++i)
    if (!(std::abs(values[i]) <= limit))
      Fail(file, Prefix(context) + key + "[" + std::to_string(i) + "] is " + FormatNumber(values[i]) +
                     ", beyond ±" + FormatNumber(limit) + " " + unit);
  return values;
}

/// Number(), also within [low, high].
double NumberIn(const json& value, double low, double high, const std::string& file, const std::string& what,
                const std::string& unit) {
  const double number = Number(value, file, what);
  if (!(number >= low && number <= high))
    Fail(file, what + " is " + FormatNumber(number) + ", expected " + FormatNumber(low) + ".." + FormatNumber(high) +
                   (unit.empty() ? "" : " " + unit));
  return number;
}

std::string String(const json& value, const std::string& file, const std::string& what) {
  if (!value.is_string()) Fail(file, what + " must be a string, found " + TypeName(value));
  return value.get<std::string>();
}

/// Why the row-major 3×3 `r` is no rotation within 1e-3 ("is not a rotation: entry 4 is 2, beyond ±1"), or
/// empty when it is one; `*R` is its matrix.
std::string RotationProblem(const double* r, Eigen::Matrix3d* R) {
  *R << r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8];
  // A rotation's entries lie in [-1, 1]: refused first, so that RᵀR of 1e300s
  // cannot overflow into Inf − Inf = NaN, which no comparison would catch.
  for (size_t i = 0; i < 9; ++i)
    if (!(std::abs(r[i]) <= 1 + 1e-3))
      return "is not a rotation: entry " + std::to_string(i) + " is " + FormatNumber(r[i]) + ", beyond ±1";
  const double error = (R->transpose() * *R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(error <= 1e-3)) return "is not a rotation: |RᵀR − I| = " + std::to_string(error) + " exceeds 1e-3";
  if (!(R->determinant() > 0)) return "is a reflection (determinant < 0), not a rotation";
  return {};
}

/// A rotation within tolerance (RotationProblem's), re-orthonormalized so that later maths sees an exact one.
Eigen::Matrix3d Orthonormalized(const Eigen::Matrix3d& R) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return svd.matrixU() * svd.matrixV().transpose();
}

Eigen::Matrix3d Rotation(const std::vector<double>& r, const std::string& file, const std::string& context,
                         const std::string& key) {
  Eigen::Matrix3d R;
  const std::string problem = RotationProblem(r.data(), &R);
  if (!problem.empty()) Fail(file, Prefix(context) + key + " " + problem);
  return Orthonormalized(R);
}

Eigen::Isometry3d Pose(const Eigen::Matrix3d& R, const double* t_mm) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = Eigen::Vector3d(t_mm[0], t_mm[1], t_mm[2]) * 1e-3;
  return X;
}

Eigen::Isometry3d Pose(const Eigen::Matrix3d& R, const std::vector<double>& t_mm) { return Pose(R, t_mm.data()); }

/// Parses a frame key "17" of a BOP scene file; must be within [0, num_frames).
int FrameKey(const std::string& key, int num_frames, const std::string& file) {
  // Canonical only: "05", " 5" and "+5" would all be frame 5, silently merged.
  if (!IsCanonicalDecimal(key, 9))
    Fail(file, "frame key " + Quoted(key) + " is not a frame index (decimal digits without sign, spaces or leading zeros)");
  const long frame = std::strtol(key.c_str(), nullptr, 10);
  if (frame < 0 || frame >= num_frames)
    Fail(file, "frame \"" + key + "\" is outside 0.." + std::to_string(num_frames - 1) + " (num_frames " +
                   std::to_string(num_frames) + " in demo.json)");
  return static_cast<int>(frame);
}

void CheckSimplePolygon(const Polygon2& polygon, const std::string& file, const std::string& context) {
  const size_t n = polygon.size();
  if (n < 3) Fail(file, context + ": a polygon needs at least 3 vertices, found " + std::to_string(n));
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      if (adjacent) continue;
      if (planar::SegmentsIntersect(polygon[i], polygon[(i + 1) % n], polygon[j], polygon[(j + 1) % n], nullptr))
        Fail(file, context + ": polygon is not simple (edge " + std::to_string(i) + " crosses edge " +
                       std::to_string(j) + ")");
    }
  }
  for (size_t i = 0; i < n; ++i)
    if ((polygon[i] - polygon[(i + 1) % n]).norm() < 1e-12)
      Fail(file, context + ": polygon repeats vertex " + std::to_string(i));
  if (std::abs(planar::SignedArea(polygon)) < 1e-12) Fail(file, context + ": polygon has zero area");
}

/// A path from a bundle file, which must stay inside `folder`.
fs::path InsideFolder(const fs::path& folder, const std::string& relative, const std::string& file,
                      const std::string& key) {
  const fs::path candidate(relative);
  if (relative.empty()) Fail(file, key + " is empty");
  if (candidate.is_absolute()) Fail(file, key + " \"" + relative + "\" is absolute; it must be relative to its folder");
  const fs::path base = fs::weakly_canonical(folder);
  const fs::path resolved = fs::weakly_canonical(folder / candidate);
  const auto mismatch = std::mismatch(base.begin(), base.end(), resolved.begin(), resolved.end());
  if (mismatch.first != base.end()) Fail(file, key + " \"" + relative + "\" leaves its folder");
  return resolved;
}

/// A file of the bundle by its fixed name: it may be a symbolic link, but
/// not to a place outside the bundle (a downloaded dataset must not make
/// the importer read, hash and store other files of the machine).
fs::path InBundle(const fs::path& root, const std::string& relative) {
  const fs::path path = root / relative;
  const fs::path base = fs::weakly_canonical(root);
  const fs::path resolved = fs::weakly_canonical(path);
  const auto mismatch = std::mismatch(base.begin(), base.end(), resolved.begin(), resolved.end());
  if (mismatch.first != base.end()) Fail(relative, "is a link to " + resolved.string() + ", outside the dataset folder");
  return path;
}

/// `path` for a message: relative to the bundle's `root` where inside it.
std::string BundleName(const fs::path& root, const fs::path& path) {
  const fs::path relative = path.lexically_relative(root);
  if (relative.empty() || *relative.begin() == "..") return path.string();
  return relative.string();
}

/// `body()`, with a std::filesystem error (a link loop, a folder that cannot
/// be listed) turned into the one-line BundleError naming the file.
template <class Body>
auto Guarded(const fs::path& root, Body&& body) -> decltype(body()) {
  try {
    return body();
  } catch (const fs::filesystem_error& e) {
    Fail(e.path1().empty() ? root.string() : BundleName(root, e.path1()), "cannot be read: " + e.code().message());
  }
}

/// camera.json's `key` ("width", "height"): an integer number of pixels in
/// 1..kMaxImageSide (640.7, -5 and 1e20 are refused; 1e20 cast to int was
/// undefined behaviour).
int ImageSide(const json& camera, const char* key) {
  const double side = Number(Require(camera, key, "camera.json", ""), "camera.json", key);
  if (!(side >= 1 && side <= kMaxImageSide && side == std::floor(side)))
    Fail("camera.json", std::string(key) + " is " + FormatNumber(side) + ", expected a whole number of pixels in 1.." +
                            std::to_string(kMaxImageSide));
  return static_cast<int>(side);
}

/// A file of the bundle at a fixed name, checked (InspectFile, InBundle);
/// nullopt when nothing is there.
std::optional<fs::path> OptionalFile(const fs::path& root, const std::string& relative) {
  if (InspectFile(root / relative, relative) == Entry::kAbsent) return std::nullopt;
  return InBundle(root, relative);
}

fs::path RequiredFile(const fs::path& root, const std::string& relative) {
  const auto path = OptionalFile(root, relative);
  if (!path) Fail(relative, "missing");
  return *path;
}

/// Why a demo folder name is no demo id (empty when it is one): letters,
/// digits, '_', '-' and '.', not starting with '-' (names starting with '.'
/// are hidden folders, which ListDemos skips).
std::string DemoIdProblem(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name[0] == '-') return "starts with '-'";
  for (const char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' || c == '.'))
      return "has a character other than letters, digits, '_', '-' and '.'";
  return {};
}

/// Why `text` is no decimal number (strtod alone takes " 5", "0x3", "inf");
/// empty when it is one. Underflow (1e-320) is the tiny value it rounds to,
/// as in JSON; overflow (1e999) is "out of range".
std::string DoubleProblem(const std::string& text, double* value) {
  if (text.empty()) return "is empty, not a number";
  std::string word = text.substr(text[0] == '-' || text[0] == '+' ? 1 : 0);
  std::transform(word.begin(), word.end(), word.begin(), [](unsigned char c) { return std::tolower(c); });
  if (word == "nan" || word == "inf" || word == "infinity") {  // the caller says "not finite"
    *value = std::strtod(text.c_str(), nullptr);
    return {};
  }
  if (text.find_first_not_of("0123456789+-.eE") != std::string::npos || text.find_first_of("0123456789") == std::string::npos)
    return Quoted(text) + " is not a decimal number";
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return Quoted(text) + " is not a decimal number";
  if (errno == ERANGE && !std::isfinite(*value)) return Quoted(text) + " is out of range (beyond ±1.8e308)";
  return {};
}

/// Why `text` is no decimal integer ("-" and digits only: "0x3", "3.0" and
/// "1e2" are not); empty when it is one, in `*value`.
std::string IntegerProblem(const std::string& text, long long* value) {
  const size_t digits = text.size() - (!text.empty() && text[0] == '-' ? 1 : 0);
  if (digits == 0 || text.find_first_not_of("0123456789", text.size() - digits) != std::string::npos)
    return Quoted(text) + " is not a decimal integer";
  errno = 0;
  *value = std::strtoll(text.c_str(), nullptr, 10);
  if (errno == ERANGE) return Quoted(text) + " is out of range";
  return {};
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  for (char c : line) {
    if (c == ',') {
      fields.push_back(field);
      field.clear();
    } else if (c != '\r') {
      field.push_back(c);
    }
  }
  fields.push_back(field);
  return fields;
}

std::vector<std::string> SplitSpaces(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  std::string token;
  while (in >> token) out.push_back(token);
  return out;
}

}  // namespace

// ------------------------------------------------------------------ Parsers

Domain ParseDomainJson(const std::string& text, const std::string& file) {
  const json root = ParseJson(text, file);
  if (!root.is_object()) Fail(file, "expected a JSON object at the top level, found " + std::string(TypeName(root)));
  Domain domain;
  if (root.contains("name")) domain.name = String(root["name"], file, "name");

  const json& table = Require(root, "table", file, "");
  const auto table_min =
      Bounded(Numbers(Require(table, "min", file, "table"), 2, file, "table", "min"), kMaxCoordinateM, "m", file, "table", "min");
  const auto table_max =
      Bounded(Numbers(Require(table, "max", file, "table"), 2, file, "table", "max"), kMaxCoordinateM, "m", file, "table", "max");
  domain.table_min = Eigen::Vector2d(table_min[0], table_min[1]);
  domain.table_max = Eigen::Vector2d(table_max[0], table_max[1]);
  if (!(domain.table_max.array() > domain.table_min.array()).all())
    Fail(file, "table: max must exceed min in x and y");

  const json& regions = Require(root, "regions", file, "");
  if (!regions.is_object()) Fail(file, "regions must be an object of name → polygon, found " + std::string(TypeName(regions)));
  for (const auto& [name, polygon_json] : regions.items()) {
    if (!IsAtomName(name))
      Fail(file, "regions: " + Quoted(name) +
                     " is not a region name: letters, digits, '_', '-' and '.' only (as region_predicates name them)");
    const std::string context = "regions." + name;
    if (!polygon_json.is_array()) Fail(file, context + " must be an array of [x, y] points");
    Region region;
    region.name = name;
    for (size_t i = 0; i < polygon_json.size(); ++i) {
      const std::string vertex = "vertex " + std::to_string(i);
      const auto xy = Bounded(Numbers(polygon_json[i], 2, file, context, vertex), kMaxCoordinateM, "m", file, context, vertex);
      region.polygon.emplace_back(xy[0], xy[1]);
    }
    CheckSimplePolygon(region.polygon, file, context);
    if (planar::SignedArea(region.polygon) < 0) std::reverse(region.polygon.begin(), region.polygon.end());
    domain.regions.push_back(std::move(region));
  }

  if (root.contains("region_predicates")) {
    const json& predicates = root["region_predicates"];
    if (!predicates.is_object()) Fail(file, "region_predicates must be an object of name → [region, ...]");
    for (const auto& [name, list] : predicates.items()) {
      if (!IsAtomName(name))
        Fail(file, "region_predicates: " + Quoted(name) + " is not a predicate name: " + NameRule("predicates"));
      const std::string context = "region_predicates." + name;
      if (name == kInPredicate || name == kCookedPredicate)
        Fail(file, context + ": \"" + name + "\" is the built-in predicate " + name +
                       (name == kInPredicate ? "(X,C)" : "(X)") + " (FORMATS.md, Atoms); choose another name");
      if (!list.is_array()) Fail(file, context + " must be an array of region names, found " + TypeName(list));
      RegionPredicate predicate;
      predicate.name = name;
      for (const auto& region : list) {
        const std::string region_name = String(region, file, context + " entry");
        if (domain.FindRegion(region_name) == nullptr)
          Fail(file, context + ": unknown region \"" + region_name + "\"");
        predicate.regions.push_back(region_name);
      }
      domain.region_predicates.push_back(std::move(predicate));
    }
  }

  const json& objects = Require(root, "objects", file, "");
  if (!objects.is_object() || objects.empty()) Fail(file, "objects must be a non-empty object of name → {obj_id}");
  std::set<int> ids;
  for (const auto& [name, spec] : objects.items()) {
    if (!IsAtomName(name)) Fail(file, "objects: " + Quoted(name) + " is not an object name: " + NameRule("objects"));
    const std::string context = "objects." + name;
    ObjectModel object;
    object.name = name;
    const json& id = Require(spec, "obj_id", file, context);
    if (!id.is_number_integer()) Fail(file, context + ".obj_id must be an integer, found " + TypeName(id));
    if (id.get<int64_t>() <= 0) Fail(file, context + ".obj_id must be positive");
    if (id.get<int64_t>() > std::numeric_limits<int>::max()) Fail(file, context + ".obj_id is too large");
    object.obj_id = id.get<int>();
    if (!ids.insert(object.obj_id).second) Fail(file, context + ": obj_id " + std::to_string(object.obj_id) + " is used twice");
    for (const char* flag : {"ingredient", "container"}) {
      if (!spec.contains(flag)) continue;
      if (!spec[flag].is_boolean()) Fail(file, context + "." + flag + " must be true or false, found " + TypeName(spec[flag]));
      (std::string(flag) == "ingredient" ? object.ingredient : object.container) = spec[flag].get<bool>();
    }
    if (spec.contains("mesh")) {
      object.mesh_file = String(spec["mesh"], file, context + ".mesh");
      if (object.mesh_file.empty()) Fail(file, context + ".mesh is empty (name a mesh file, or leave the key out)");
    }
    domain.objects.push_back(std::move(object));
  }
  std::sort(domain.objects.begin(), domain.objects.end(),
            [](const ObjectModel& a, const ObjectModel& b) { return a.obj_id < b.obj_id; });

  if (root.contains("cook_seconds")) {
    domain.cook_seconds = Number(root["cook_seconds"], file, "cook_seconds");
    if (domain.cook_seconds < 0) Fail(file, "cook_seconds must not be negative");
    domain.cook_seconds = NumberIn(root["cook_seconds"], 0, kMaxSeconds, file, "cook_seconds", "s");
  }
  return domain;
}

DemoInfo ParseDemoJson(const std::string& text, const std::string& file, const std::string& demo_id,
                       const Domain* domain) {
  const json root = ParseJson(text, file);
  if (!root.is_object()) Fail(file, "expected a JSON object at the top level, found " + std::string(TypeName(root)));
  DemoInfo info;
  info.id = demo_id;
  info.fps = Number(Require(root, "fps", file, ""), file, "fps");
  if (info.fps <= 0) Fail(file, "fps must be positive");
  info.fps = NumberIn(root["fps"], kMinFps, kMaxFps, file, "fps", "frames a second");
  const json& frames = Require(root, "num_frames", file, "");
  if (!frames.is_number_integer()) Fail(file, "num_frames must be an integer, found " + std::string(TypeName(frames)));
  // Tracks are held densely (one pose per object and frame), so the count bounds memory: a million frames
  // is about ten hours at 30 fps and some hundreds of megabytes of poses a demo.
  constexpr int64_t kMaxFrames = 1'000'000;
  if (frames.get<int64_t>() <= 0 || frames.get<int64_t>() > kMaxFrames) Fail(file, "num_frames must be in 1..1000000");
  info.num_frames = frames.get<int>();
  if (root.contains("task")) info.task = String(root["task"], file, "task");
  if (root.contains("goal")) {
    const json& goal = root["goal"];
    if (!goal.is_array()) Fail(file, "goal must be an array of atoms, found " + std::string(TypeName(goal)));
    for (size_t i = 0; i < goal.size(); ++i) {
      const std::string key = "goal[" + std::to_string(i) + "]";
      std::string atom = String(goal[i], file, key);
      std::string problem;
      if (domain) problem = AtomProblem(*domain, atom, "domain.json");
      else if (const std::string syntax = AtomSyntaxProblem(atom); !syntax.empty())
        problem = "malformed atom: " + syntax;
      if (!problem.empty()) Fail(file, key + " " + Quoted(atom) + ": " + problem);
      info.goal.push_back(std::move(atom));
    }
    info.goal = SortedUnique(std::move(info.goal));  // a set: an atom listed twice counts once
    info.has_goal = true;
  }
  if (root.contains("blocking_object")) {
    info.blocking_object = String(root["blocking_object"], file, "blocking_object");
    if (info.blocking_object.empty())
      Fail(file, "blocking_object is empty (name an object of domain.json, or leave the key out)");
    if (domain && !domain->FindObject(info.blocking_object))
      Fail(file, "blocking_object " + Quoted(info.blocking_object) + " is not an object of domain.json");
  }
  if (root.contains("video")) {
    info.video = String(root["video"], file, "video");
    if (info.video.empty()) Fail(file, "video is empty (name the video in the demo folder, or leave the key out)");
  }
  return info;
}

DemoCamera ParseSceneCamera(const std::string& text, const std::string& file, int num_frames,
                            const SceneCameraRules& rules) {
  const json root = ParseJson(text, file);
  if (!root.is_object() || root.empty()) Fail(file, "expected an object of frame → camera");
  std::map<int, CameraFrame> frames;
  for (const auto& [key, entry] : root.items()) {
    const int frame = FrameKey(key, num_frames, file);
    const std::string context = "frame \"" + key + "\"";
    CameraFrame camera;
    const auto K = Numbers(Require(entry, "cam_K", file, context), 9, file, context, "cam_K");
    camera.K << K[0], K[1], K[2], K[3], K[4], K[5], K[6], K[7], K[8];
    if (K[0] <= 0 || K[4] <= 0) Fail(file, context + ": cam_K must have positive focal lengths");
    Bounded(K, kMaxPixels, "pixels", file, context, "cam_K");
    if (std::abs(K[6]) > 1e-9 || std::abs(K[7]) > 1e-9 || std::abs(K[8] - 1) > 1e-9)
      Fail(file, context + ": cam_K's last row must be 0 0 1");
    const bool has_pose = entry.contains("cam_R_w2c") || entry.contains("cam_t_w2c");
    if (rules.static_X_CW && has_pose)
      Fail(file, context + ": has cam_R_w2c/cam_t_w2c, and " + rules.static_from +
                     " gives the scene a static camera pose too (give the camera pose in one place)");
    if (rules.static_X_CW) {
      camera.X_CW = *rules.static_X_CW;
    } else {
      // BOP datasets often lack the world pose: their world is no table frame (z up, table at z = 0).
      if (rules.sparse && !has_pose)
        Fail(file, context + ": no cam_R_w2c/cam_t_w2c, so the camera's pose in the table frame is unknown (give the "
                             "scene a static camera pose, cam_R_w2c and cam_t_w2c, in demos.json)");
      const auto R = Numbers(Require(entry, "cam_R_w2c", file, context), 9, file, context, "cam_R_w2c");
      const auto t = Bounded(Numbers(Require(entry, "cam_t_w2c", file, context), 3, file, context, "cam_t_w2c"),
                             kMaxCoordinateMm, "mm", file, context, "cam_t_w2c");
      camera.X_CW = Pose(Rotation(R, file, context, "cam_R_w2c"), t);
    }
    frames[frame] = camera;
  }
  DemoCamera camera;
  if (frames.size() == 1 && frames.count(0)) {
    camera.frames.push_back(frames[0]);
    return camera;
  }
  if (rules.sparse) {
    // im_ids: listed sparsely. All alike (a static camera, listed per image as BOP does) is one camera.
    const CameraFrame& first = frames.begin()->second;
    const bool alike = std::all_of(frames.begin(), frames.end(), [&](const auto& item) {
      return item.second.K == first.K && item.second.X_CW.matrix() == first.X_CW.matrix();
    });
    if (rules.listed) {
      rules.listed->assign(static_cast<size_t>(num_frames), false);
      for (const auto& item : frames) (*rules.listed)[static_cast<size_t>(item.first)] = true;
    }
    if (alike) {
      camera.frames.push_back(first);
      return camera;
    }
    const CameraFrame* held = &first;
    for (int frame = 0; frame < num_frames; ++frame) {
      const auto it = frames.find(frame);
      if (it != frames.end()) held = &it->second;
      camera.frames.push_back(*held);
    }
    return camera;
  }
  for (int frame = 0; frame < num_frames; ++frame) {
    const auto it = frames.find(frame);
    if (it == frames.end())
      Fail(file, "frame \"" + std::to_string(frame) +
                     "\" is missing (list frame \"0\" only for a static camera, or every frame)");
    camera.frames.push_back(it->second);
  }
  return camera;
}

namespace {

/// `count` numbers into `out`, as the array `[n, n, ...]` each finite (Numbers() accepts it).
bool StrictNumbers(StrictJsonReader& in, size_t count, double* out) {
  if (!in.Consume('[')) return false;
  StrictJsonNumber number;
  for (size_t i = 0; i < count; ++i) {
    if ((i > 0 && !in.Consume(',')) || !in.Number(&number) || !std::isfinite(number.value)) return false;
    out[i] = number.value;
  }
  return in.Consume(']');
}

}  // namespace

namespace detail {

std::optional<CameraFramePoses> ParseSceneGtStrict(const std::string& text, int num_frames, const Domain& domain) {
  if (num_frames < 0) return std::nullopt;
  StrictJsonReader in(text);
  CameraFramePoses poses(static_cast<size_t>(num_frames));
  std::vector<bool> frame_seen(static_cast<size_t>(num_frames), false);
  // Per object, the last rotation read and what it became: an object at rest lists the same numbers frame
  // after frame, and the check and the orthonormalization are pure functions of them.
  struct LastRotation {
    double r[9];
    Eigen::Matrix3d R;
  };
  std::map<int, LastRotation> last;
  if (!in.Consume('{')) return std::nullopt;
  bool first_frame = true;
  while (!in.Consume('}')) {
    std::string_view key;
    if ((!first_frame && !in.Consume(',')) || !in.String(&key) || !in.Consume(':') || !in.Consume('['))
      return std::nullopt;
    first_frame = false;
    // FrameKey's rule: canonical decimal, at most 9 digits, within the demo; a key given once.
    if (key.empty() || key.size() > 9 || (key[0] == '0' && key.size() > 1)) return std::nullopt;
    long frame = 0;
    for (const char c : key) {
      if (c < '0' || c > '9') return std::nullopt;
      frame = 10 * frame + (c - '0');
    }
    if (frame >= num_frames || frame_seen[static_cast<size_t>(frame)]) return std::nullopt;
    frame_seen[static_cast<size_t>(frame)] = true;
    std::map<int, Eigen::Isometry3d>& listed = poses[static_cast<size_t>(frame)];
    bool first_entry = true;
    while (!in.Consume(']')) {
      if ((!first_entry && !in.Consume(',')) || !in.Consume('{')) return std::nullopt;
      first_entry = false;
      // The three fields, each once, in any order; no other.
      bool has_id = false, has_R = false, has_t = false;
      int obj_id = 0;
      double r[9], t[3];
      bool first_field = true;
      while (!in.Consume('}')) {
        std::string_view field;
        if ((!first_field && !in.Consume(',')) || !in.String(&field) || !in.Consume(':')) return std::nullopt;
        first_field = false;
        if (field == "obj_id" && !has_id) {
          StrictJsonNumber id;
          if (!in.Number(&id) || !id.integer || !id.fits_int64 || id.as_int64 < 1 ||
              id.as_int64 > std::numeric_limits<int>::max())
            return std::nullopt;
          obj_id = static_cast<int>(id.as_int64);
          has_id = true;
        } else if (field == "cam_R_m2c" && !has_R) {
          if (!StrictNumbers(in, 9, r)) return std::nullopt;
          has_R = true;
        } else if (field == "cam_t_m2c" && !has_t) {
          if (!StrictNumbers(in, 3, t)) return std::nullopt;
          has_t = true;
        } else {
          return std::nullopt;
        }
      }
      // ParseSceneGt's checks, in its order.
      if (!has_id || domain.FindObjectById(obj_id) == nullptr || !has_R || !has_t) return std::nullopt;
      if (t[0] == -1 && t[1] == -1 && t[2] == -1) continue;  // BOP: not observed
      for (const double v : t)
        if (!(std::abs(v) <= kMaxCoordinateMm)) return std::nullopt;
      if (listed.count(obj_id)) return std::nullopt;
      const auto previous = last.find(obj_id);
      if (previous == last.end() || std::memcmp(previous->second.r, r, sizeof r) != 0) {
        Eigen::Matrix3d R;
        if (!RotationProblem(r, &R).empty()) return std::nullopt;
        LastRotation& entry = last[obj_id];
        std::memcpy(entry.r, r, sizeof r);
        entry.R = Orthonormalized(R);
      }
      listed[obj_id] = Pose(last[obj_id].R, t);
    }
  }
  if (!in.AtEnd()) return std::nullopt;
  return poses;
}

CameraFramePoses ParseSceneGtDocument(const std::string& text, const std::string& file, int num_frames,
                                      const Domain& domain) {
  const json root = ParseJson(text, file);
  if (!root.is_object()) Fail(file, "expected an object of frame → [poses]");
  CameraFramePoses poses(static_cast<size_t>(num_frames));
  for (const auto& [key, list] : root.items()) {
    const int frame = FrameKey(key, num_frames, file);
    if (!list.is_array()) Fail(file, "frame \"" + key + "\" must be an array of poses, found " + TypeName(list));
    for (size_t i = 0; i < list.size(); ++i) {
      const json& entry = list[i];
      std::string context = "frame \"" + key + "\", entry " + std::to_string(i);
      const json& id = Require(entry, "obj_id", file, context);
      if (!id.is_number_integer()) Fail(file, context + ": obj_id must be an integer, found " + TypeName(id));
      // Checked before narrowing: 4294967298 must not become obj_id 2.
      if (id.get<int64_t>() < 1 || id.get<int64_t>() > std::numeric_limits<int>::max())
        Fail(file, context + ": unknown obj_id " + id.dump() + " (not in domain.json)");
      const int obj_id = id.get<int>();
      context = "frame \"" + key + "\", obj_id " + std::to_string(obj_id);
      if (domain.FindObjectById(obj_id) == nullptr) Fail(file, context + ": unknown obj_id (not in domain.json)");
      const auto R = Numbers(Require(entry, "cam_R_m2c", file, context), 9, file, context, "cam_R_m2c");
      const auto t = Numbers(Require(entry, "cam_t_m2c", file, context), 3, file, context, "cam_t_m2c");
      if (t[0] == -1 && t[1] == -1 && t[2] == -1) continue;  // BOP: not observed
      Bounded(t, kMaxCoordinateMm, "mm", file, context, "cam_t_m2c");
      if (poses[static_cast<size_t>(frame)].count(obj_id)) Fail(file, context + ": listed twice in the frame");
      poses[static_cast<size_t>(frame)][obj_id] = Pose(Rotation(R, file, context, "cam_R_m2c"), t);
    }
  }
  return poses;
}

}  // namespace detail

CameraFramePoses ParseSceneGt(const std::string& text, const std::string& file, int num_frames, const Domain& domain) {
  // Most files are well formed: read without a JSON document. Anything the strict reader refuses is read again
  // with the document, whose checks name what is wrong.
  if (auto poses = detail::ParseSceneGtStrict(text, num_frames, domain)) return std::move(*poses);
  return detail::ParseSceneGtDocument(text, file, num_frames, domain);
}

namespace {

const char* const kPosesCsvHeader = "scene_id,im_id,obj_id,score,R,t,time";

/// One row of a BOP19 results file, its ids and score checked.
struct PosesCsvRow {
  std::vector<std::string> fields;
  std::string where;  ///< "line N"
  long long scene = 0, im = 0, obj = 0;
  double score = 0;
};

/// The shared line parser of poses.csv and of a results file for the whole
/// dataset: false for a blank line and for the header (checked, in
/// `*header_seen`); otherwise the row with its scene_id, im_id, obj_id
/// (1..INT_MAX) and score checked. The pose is PosesCsvPose's.
bool ParsePosesCsvLine(std::string line, int line_number, const std::string& file, bool* header_seen,
                       PosesCsvRow* row) {
  static const std::vector<std::string> header = {"scene_id", "im_id", "obj_id", "score", "R", "t", "time"};
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.find_first_not_of(" \t") == std::string::npos) return false;
  row->fields = SplitCsvLine(line);
  row->where = "line " + std::to_string(line_number);
  const auto& fields = row->fields;
  const std::string& where = row->where;
  if (!*header_seen) {
    if (fields != header) Fail(file, where + ": expected the header " + kPosesCsvHeader);
    *header_seen = true;
    return false;
  }
  if (fields.size() != header.size())
    Fail(file, where + ": " + std::to_string(fields.size()) + " fields, expected 7");
  if (auto problem = IntegerProblem(fields[0], &row->scene); !problem.empty()) Fail(file, where + ": scene_id " + problem);
  if (auto problem = IntegerProblem(fields[1], &row->im); !problem.empty()) Fail(file, where + ": im_id " + problem);
  if (auto problem = IntegerProblem(fields[2], &row->obj); !problem.empty()) Fail(file, where + ": obj_id " + problem);
  if (auto problem = DoubleProblem(fields[3], &row->score); !problem.empty()) Fail(file, where + ": score " + problem);
  if (!std::isfinite(row->score)) Fail(file, where + ": score is not a finite number");
  return true;
}

/// The row's R and t (mm) as X_CO in metres, checked.
Eigen::Isometry3d PosesCsvPose(const PosesCsvRow& row, const std::string& file) {
  const std::string& where = row.where;
  auto numbers = [&](const std::string& field, size_t expected, const char* name) {
    const auto tokens = SplitSpaces(field);
    if (tokens.size() != expected)
      Fail(file, where + ": " + name + " has " + std::to_string(tokens.size()) + " numbers, expected " +
                     std::to_string(expected));
    std::vector<double> values;
    for (const auto& token : tokens) {
      double v = 0;
      if (auto problem = DoubleProblem(token, &v); !problem.empty()) Fail(file, where + ": " + name + ": " + problem);
      if (!std::isfinite(v)) Fail(file, where + ": " + name + " is not finite");
      values.push_back(v);
    }
    return values;
  };
  const auto R = numbers(row.fields[4], 9, "R");
  const auto t = Bounded(numbers(row.fields[5], 3, "t"), kMaxCoordinateMm, "mm", file, where, "t");
  return Pose(Rotation(R, file, where, "R"), t);
}

std::string OutsideFrames(const std::string& im_id, int num_frames) {
  return "im_id " + im_id + " is outside 0.." + std::to_string(num_frames - 1);
}

}  // namespace

CameraFramePoses ParsePosesCsv(const std::string& text, const std::string& file, int num_frames, const Domain& domain,
                               long scene_id, FrameScores* scores) {
  CameraFramePoses poses(static_cast<size_t>(num_frames));
  FrameScores best(static_cast<size_t>(num_frames));
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  bool header_seen = false;
  PosesCsvRow row;
  while (std::getline(in, line)) {
    if (!ParsePosesCsvLine(line, ++line_number, file, &header_seen, &row)) continue;
    const std::string& where = row.where;
    if (row.scene != static_cast<long long>(scene_id))
      Fail(file, where + ": scene_id " + row.fields[0] + " does not match the demo (" + std::to_string(scene_id) + ")");
    if (row.im < 0 || row.im >= num_frames) Fail(file, where + ": " + OutsideFrames(row.fields[1], num_frames));
    if (row.obj < 1 || row.obj > std::numeric_limits<int>::max() ||
        domain.FindObjectById(static_cast<int>(row.obj)) == nullptr)
      Fail(file, where + ": unknown obj_id " + row.fields[2] + " (not in domain.json)");
    const int obj_id = static_cast<int>(row.obj);
    const Eigen::Isometry3d X_CO = PosesCsvPose(row, file);
    const size_t frame = static_cast<size_t>(row.im);
    auto it = best[frame].find(obj_id);
    if (it == best[frame].end() || row.score > it->second) {
      best[frame][obj_id] = row.score;
      poses[frame][obj_id] = X_CO;
    }
  }
  if (!header_seen) Fail(file, std::string("empty file: expected the header ") + kPosesCsvHeader);
  if (scores != nullptr) *scores = std::move(best);
  return poses;
}

static DatasetResults ReadDatasetResultsUnguarded(const fs::path& path, const std::string& file, const Domain& domain,
                                                  const std::vector<std::string>& demo_ids,
                                                  const std::string& demos_folder);

DatasetResults ReadDatasetResults(const fs::path& path, const std::string& file, const Domain& domain,
                                  const std::vector<std::string>& demo_ids, const std::string& demos_folder) {
  try {
    return ReadDatasetResultsUnguarded(path, file, domain, demo_ids, demos_folder);
  } catch (const fs::filesystem_error& e) {
    Fail(file, "cannot be read: " + e.code().message());
  }
}

static DatasetResults ReadDatasetResultsUnguarded(const fs::path& path, const std::string& file, const Domain& domain,
                                                  const std::vector<std::string>& demo_ids,
                                                  const std::string& demos_folder) {
  // scene_id → demo folder name: "000048" and "48" are scene 48; a folder name that is no number has no scene.
  std::map<long long, std::string> demo_of_scene;
  for (const auto& id : demo_ids) {
    long long scene = 0;
    if (!IntegerProblem(id, &scene).empty() || scene < 0) continue;
    const auto [it, inserted] = demo_of_scene.emplace(scene, id);
    if (!inserted)
      Fail(file, "demos " + it->second + " and " + id + " both are scene_id " + std::to_string(scene) +
                     ", so its rows would belong to both");
  }
  if (InspectFile(path, file) == Entry::kAbsent) Fail(file, "missing (--poses takes gt, csv or a results file)");
  std::ifstream in(path, std::ios::binary);
  struct stat info {};
  if (!in || ::stat(path.c_str(), &info) != 0 || !S_ISREG(info.st_mode)) Fail(file, "not a regular file");
  DatasetResults results;
  results.file = file;
  Sha256 hash;
  std::map<long long, Sha256> scene_hash;
  std::string line;
  int line_number = 0;
  bool header_seen = false;
  PosesCsvRow row;
  while (std::getline(in, line)) {
    hash.Update(line);
    hash.Update("\n");
    if (!ParsePosesCsvLine(line, ++line_number, file, &header_seen, &row)) continue;
    const std::string& where = row.where;
    const auto demo = demo_of_scene.find(row.scene);
    if (demo == demo_of_scene.end())
      Fail(file, where + ": scene_id " + row.fields[0] +
                     " is not a demo of the dataset (no folder under " + demos_folder + "/ has that number)");
    if (row.im < 0) Fail(file, where + ": im_id " + row.fields[1] + " is negative");
    if (row.im > std::numeric_limits<int>::max()) Fail(file, where + ": im_id " + row.fields[1] + " is out of range");
    const Eigen::Isometry3d X_CO = PosesCsvPose(row, file);
    ++results.rows;
    SceneResults& scene = results.scenes[demo->second];
    if (row.im > scene.max_im_id) {
      scene.max_im_id = static_cast<int>(row.im);
      scene.max_im_line = line_number;
    }
    ++scene.rows;
    // Objects of other datasets (an estimator's results cover all its objects) are skipped, as in
    // models_info.json; poses.csv, written for one demo, refuses them.
    if (row.obj < 1 || row.obj > std::numeric_limits<int>::max() ||
        domain.FindObjectById(static_cast<int>(row.obj)) == nullptr) {
      ++results.skipped_rows;
      results.skipped_obj_ids.insert(row.obj);
      continue;
    }
    scene_hash[row.scene].Update(line + "\n");
    const std::pair<int, int> key(static_cast<int>(row.im), static_cast<int>(row.obj));
    auto it = scene.best.find(key);
    if (it == scene.best.end()) {
      scene.best.emplace(key, std::make_pair(row.score, X_CO));
    } else if (row.score > it->second.first) {
      it->second = std::make_pair(row.score, X_CO);
    }
  }
  if (in.bad()) Fail(file, std::string("cannot be read: ") + std::strerror(errno));
  if (!header_seen) Fail(file, std::string("empty file: expected the header ") + kPosesCsvHeader);
  for (auto& [scene_id, scene_sha] : scene_hash) results.scenes[demo_of_scene[scene_id]].sha256 = scene_sha.HexDigest();
  results.sha256 = hash.HexDigest();
  return results;
}

namespace {

ObjectSymmetries ParseSymmetries(const json& entry, const std::string& file, const std::string& context) {
  ObjectSymmetries symmetries;
  if (const auto it = entry.find("symmetries_continuous"); it != entry.end()) {
    if (!it->is_array())
      Fail(file, context + ": symmetries_continuous must be an array of {\"axis\", \"offset\"}, found " +
                     TypeName(*it));
    for (size_t i = 0; i < it->size(); ++i) {
      const json& item = (*it)[i];
      const std::string key = "symmetries_continuous[" + std::to_string(i) + "]";
      if (!item.is_object()) Fail(file, context + ": " + key + " must be an object {\"axis\", \"offset\"}, found " + TypeName(item));
      const auto axis = Numbers(Require(item, "axis", file, context + ": " + key), 3, file, context, key + ".axis");
      ContinuousSymmetry symmetry;
      symmetry.axis = Eigen::Vector3d(axis[0], axis[1], axis[2]);
      // stableNorm: norm() of [0, 0, 1e300] overflows to Inf and would normalize the axis to zero.
      const double norm = symmetry.axis.stableNorm();
      if (!(norm > 1e-9)) Fail(file, context + ": " + key + ".axis is zero");
      if (!std::isfinite(norm)) Fail(file, context + ": " + key + ".axis has no finite length");
      symmetry.axis /= norm;
      if (!symmetry.axis.allFinite() || !(std::abs(symmetry.axis.norm() - 1) < 1e-9))
        Fail(file, context + ": " + key + ".axis does not normalize to a unit vector");
      if (const auto offset = item.find("offset"); offset != item.end()) {
        const auto mm = Bounded(Numbers(*offset, 3, file, context, key + ".offset"), kMaxCoordinateMm, "mm", file,
                                context, key + ".offset");
        symmetry.offset = Eigen::Vector3d(mm[0], mm[1], mm[2]) * 1e-3;
      }
      symmetries.continuous.push_back(symmetry);
    }
  }
  if (const auto it = entry.find("symmetries_discrete"); it != entry.end()) {
    if (!it->is_array())
      Fail(file, context + ": symmetries_discrete must be an array of 4×4 transforms (16 numbers each), found " +
                     TypeName(*it));
    for (size_t i = 0; i < it->size(); ++i) {
      const std::string key = "symmetries_discrete[" + std::to_string(i) + "]";
      const auto m = Numbers((*it)[i], 16, file, context, key);
      for (int c = 0; c < 4; ++c) {
        const double expected = c == 3 ? 1.0 : 0.0;
        if (std::abs(m[static_cast<size_t>(12 + c)] - expected) > 1e-6) {
          std::ostringstream row;
          row << m[12] << " " << m[13] << " " << m[14] << " " << m[15];
          Fail(file, context + ": " + key + ": the last row is " + row.str() + ", expected 0 0 0 1");
        }
      }
      const std::vector<double> r = {m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10]};
      const Eigen::Matrix3d R = Rotation(r, file, context, key + " (its 3×3 part)");
      Bounded({m[3], m[7], m[11]}, kMaxCoordinateMm, "mm", file, context, key + " (its translation)");
      const Eigen::Vector3d t_mm(m[3], m[7], m[11]);
      // The identity is no symmetry worth keeping (some files list it).
      if ((R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9 && t_mm.norm() < 1e-6) continue;
      symmetries.discrete.push_back(Pose(R, {t_mm.x(), t_mm.y(), t_mm.z()}));
    }
  }
  return symmetries;
}

}  // namespace

std::map<int, ModelInfo> ParseModelsInfo(const std::string& text, const std::string& file, const Domain& domain) {
  const json info = ParseJson(text, file);
  if (!info.is_object()) Fail(file, "expected an object of obj_id → model info, found " + std::string(TypeName(info)));
  std::map<int, ModelInfo> models;
  for (const auto& [key, entry] : info.items()) {
    // Canonical only: "05" and "5" would be one object, one entry silently lost.
    if (!IsCanonicalDecimal(key, 18))
      Fail(file, "key " + Quoted(key) + " is not an obj_id (decimal digits without sign, spaces or leading zeros)");
    const long long id = std::strtoll(key.c_str(), nullptr, 10);
    // Checked before narrowing: "4294967298" must not become obj_id 2.
    if (id < 1 || id > std::numeric_limits<int>::max()) continue;
    const int obj_id = static_cast<int>(id);
    if (domain.FindObjectById(obj_id) == nullptr) continue;  // models of other datasets
    const std::string context = "obj_id " + key;
    if (!entry.is_object()) Fail(file, context + ": expected an object of model info, found " + TypeName(entry));
    ModelInfo model;
    if (const auto it = entry.find("diameter"); it != entry.end()) {
      const double d = Number(*it, file, context + ": diameter");
      if (d <= 0) Fail(file, context + ": diameter must be positive");
      NumberIn(*it, 0, kMaxCoordinateMm, file, context + ": diameter", "mm");
      model.diameter = d * 1e-3;
    }
    model.symmetries = ParseSymmetries(entry, file, context);
    models[obj_id] = std::move(model);
  }
  return models;
}

DemoTracks ToWorldTracks(const CameraFramePoses& poses, const FrameScores* scores, const DemoCamera& camera,
                         const Domain& domain, double fps) {
  DemoTracks tracks;
  tracks.num_frames = static_cast<int>(poses.size());
  tracks.fps = fps;
  for (const auto& object : domain.objects) {
    ObjectTrack track;
    track.obj_id = object.obj_id;
    track.samples.resize(poses.size());
    tracks.tracks.push_back(std::move(track));
  }
  for (size_t frame = 0; frame < poses.size(); ++frame) {
    const Eigen::Isometry3d X_WC = camera.At(static_cast<int>(frame)).X_CW.inverse();
    for (const auto& [obj_id, X_CO] : poses[frame]) {
      ObjectTrack* track = tracks.Find(obj_id);
      if (track == nullptr) continue;
      PoseSample& sample = track->samples[frame];
      sample.X_WO = X_WC * X_CO;
      sample.status = PoseStatus::kObserved;
      sample.score = 1.0;
      if (scores != nullptr) {
        const auto it = (*scores)[frame].find(obj_id);
        if (it != (*scores)[frame].end()) sample.score = it->second;
      }
    }
  }
  return tracks;
}

// ------------------------------------------------------------------ Bundles

// The readers proper; the public functions wrap them in Guarded.
static DomainBundle ReadDomainBundleUnguarded(const fs::path& root, const DatasetLayout& layout);
static std::vector<std::string> ListDemosUnguarded(const fs::path& root, const DatasetLayout& layout);
static DemoBundle ReadDemoBundleUnguarded(const fs::path& root, const std::string& demo_id, const Domain& domain,
                                          PoseSource source, const DatasetResults* results,
                                          const DatasetLayout& layout);

DatasetLayout BopLayout(const std::string& split, const std::string& domain_file) {
  DatasetLayout layout;
  layout.demos = split;
  layout.domain_file = domain_file;
  layout.bop = true;
  return layout;
}

/// A folder of `root` that holds BOP scenes (a folder with a scene_camera.json), for the hint that a
/// root without demos/ is a BOP dataset; empty when there is none.
static std::string BopSplitOf(const fs::path& root) {
  std::error_code error;
  std::vector<fs::path> folders;
  for (fs::directory_iterator it(root, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (!name.empty() && name[0] != '.' && name != "models" && it->is_directory(error)) folders.push_back(it->path());
  }
  std::sort(folders.begin(), folders.end());
  for (const auto& folder : folders) {
    int looked = 0;
    for (fs::directory_iterator it(folder, error), end; !error && it != end && looked < 20; it.increment(error), ++looked)
      if (fs::is_regular_file(it->path() / "scene_camera.json", error)) return folder.filename().string();
  }
  return {};
}

DomainBundle ReadDomainBundle(const fs::path& root, const DatasetLayout& layout) {
  return Guarded(root, [&] { return ReadDomainBundleUnguarded(root, layout); });
}

static DomainBundle ReadDomainBundleUnguarded(const fs::path& root, const DatasetLayout& layout) {
  std::error_code error;
  if (!fs::is_directory(root, error)) throw BundleError(OneLine(root.string() + ": not a dataset folder", kMaxMessageBytes));
  DomainBundle bundle;
  // The bundle's own domain.json, or the file given (BOP: `--domain`), named as given.
  const std::string domain_file = layout.domain_file.empty() ? "domain.json" : layout.domain_file;
  std::error_code no_demos;
  if (layout.domain_file.empty() && !OptionalFile(root, "domain.json") &&
      fs::symlink_status(root / "demos", no_demos).type() == fs::file_type::not_found) {
    // A BOP dataset as the toolkit lays it out has neither: say how to import it.
    if (const std::string split = BopSplitOf(root); !split.empty())
      Fail("domain.json", "missing (this looks like a BOP dataset, with scenes under " + split +
                              "/: import it with --split " + split + " --domain FILE)");
  }
  bundle.source_json = ReadText(layout.domain_file.empty() ? RequiredFile(root, "domain.json") : fs::path(domain_file),
                                domain_file);
  bundle.domain = ParseDomainJson(bundle.source_json, domain_file);
  Sha256 hash;
  hash.Update(bundle.source_json);

  std::map<int, ModelInfo> models;
  if (const auto info_path = OptionalFile(root, "models/models_info.json")) {
    const std::string file = "models/models_info.json";
    const std::string text = ReadText(*info_path, file);
    hash.Update(text);
    models = ParseModelsInfo(text, file, bundle.domain);
  }

  for (auto& object : bundle.domain.objects) {
    fs::path mesh_path;
    std::string mesh_file;
    if (!object.mesh_file.empty()) {
      mesh_file = object.mesh_file;
      // Before InsideFolder resolves links: a dangling link is named as one, a loop does not throw there.
      if (InspectFile(root / mesh_file, mesh_file) == Entry::kAbsent) Fail(mesh_file, "missing (mesh of " + object.name + ")");
      mesh_path = InsideFolder(root, object.mesh_file, domain_file, "objects." + object.name + ".mesh");
    } else {
      char stem[32];
      std::snprintf(stem, sizeof(stem), "obj_%06d", object.obj_id);
      for (const char* ext : {".ply", ".obj", ".stl", ".off", ".glb", ".gltf", ".dae"}) {
        // A dangling link or a FIFO under a mesh's name is an error naming it, not "no mesh".
        const std::string name = "models/" + std::string(stem) + ext;
        if (const auto path = OptionalFile(root, name)) {
          mesh_file = name;
          mesh_path = *path;
          break;
        }
      }
      if (mesh_file.empty())
        Fail("models/", "no mesh for " + object.name + " (obj_id " + std::to_string(object.obj_id) + "): expected models/" +
                            stem + ".ply, .obj or .stl");
    }
    try {
      object.mesh = LoadMesh(mesh_path.string(), 1e-3);
    } catch (const MeshError& e) {
      // "mesh 'FULL PATH': why" names the file as the bundle does already.
      std::string what = e.what();
      const std::string prefix = "mesh '" + mesh_path.string() + "': ";
      if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
      Fail(mesh_file, "mesh does not load: " + what);
    }
    object.mesh_file = mesh_file;
    hash.Update(Sha256OfFile(mesh_path.string()));
    const Eigen::AlignedBox3d bounds = object.mesh.Bounds();
    object.size = bounds.sizes();
    const auto it = models.find(object.obj_id);
    if (it != models.end()) object.symmetries = it->second.symmetries;
    if (it != models.end() && it->second.diameter) {
      object.diameter = *it->second.diameter;
    } else {
      double diameter = 0;
      const auto& v = object.mesh.vertices;
      if (v.size() <= 4000) {
        for (size_t i = 0; i < v.size(); ++i)
          for (size_t j = i + 1; j < v.size(); ++j) diameter = std::max(diameter, (v[i] - v[j]).norm());
      } else {
        diameter = object.size.norm();  // an upper bound; exact for boxes
      }
      object.diameter = diameter;
    }
  }
  bundle.sha256 = hash.HexDigest();
  return bundle;
}

std::vector<std::string> ListDemos(const fs::path& root, const DatasetLayout& layout) {
  return Guarded(root, [&] { return ListDemosUnguarded(root, layout); });
}

static std::vector<std::string> ListDemosUnguarded(const fs::path& root, const DatasetLayout& layout) {
  const std::string& folder = layout.demos;
  const fs::path demos = root / folder;
  const Entry entry = Inspect(demos, folder);
  const std::string rule = layout.bop ? "a BOP dataset has one folder per scene under its split, " + folder + "/"
                                      : "a dataset has one folder per demonstration under demos/";
  if (entry == Entry::kAbsent) {
    const std::string split = layout.bop ? std::string() : BopSplitOf(root);
    Fail(folder + "/", "missing: " + rule +
                           (split.empty() ? std::string()
                                          : " (this looks like a BOP dataset, with scenes under " + split +
                                                "/: import it with --split " + split + " --domain FILE)"));
  }
  if (entry != Entry::kFolder) Fail(folder, "not a folder: " + rule);
  std::vector<std::string> ids;
  for (const auto& item : fs::directory_iterator(demos)) {
    const std::string name = item.path().filename().string();
    // Hidden entries (.ipynb_checkpoints, .DS_Store, .git) are no demos: skipped.
    if (name.empty() || name[0] == '.') continue;
    // Files beside the demo folders (a README) are skipped; a dangling link or a loop is an error (Inspect).
    if (Inspect(item.path(), folder + "/" + name) != Entry::kFolder) continue;
    // The folder name is the demo id (FORMATS.md): it reaches messages, exports and file names.
    if (const std::string problem = DemoIdProblem(name); !problem.empty())
      Fail(folder + "/" + name, "the folder name " + Quoted(name) + " is no demo id: it " + problem +
                                " (letters, digits, '_', '-' and '.' only, not starting with '-'; rename or remove it)");
    ids.push_back(name);
  }
  std::sort(ids.begin(), ids.end());
  // Demo ids are also BOP scene ids (numbers): two folders may not name the same one.
  std::map<long, std::string> by_number;
  for (const auto& id : ids) {
    char* end = nullptr;
    const long number = std::strtol(id.c_str(), &end, 10);
    if (id.empty() || *end != '\0') continue;
    const auto [it, inserted] = by_number.emplace(number, id);
    if (!inserted)
      Fail(folder + "/" + id, "duplicate demo id: scene " + std::to_string(number) + " is also " + folder + "/" + it->second);
  }
  return ids;
}

std::string ApplyPoseStatusJson(const std::string& text, const std::string& file, const DemoCamera& camera,
                                const Domain& domain, const std::string& pose_file, DemoTracks& tracks) {
  const json root = ParseJson(text, file);
  if (!root.is_object()) Fail(file, "expected an object, found " + std::string(TypeName(root)));
  const std::string format = String(Require(root, "format", file, ""), file, "format");
  if (format != "motive.pose_status/1")
    Fail(file, "format " + Quoted(format) + " is not one this motive reads (motive.pose_status/1)");
  json filter = json::object();
  if (root.contains("track_filter")) {
    filter = root["track_filter"];
    if (!filter.is_object()) Fail(file, "track_filter must be an object, found " + std::string(TypeName(filter)));
    for (const auto& [name, value] : filter.items()) Number(value, file, "track_filter." + name);
  }
  const int num_frames = tracks.num_frames;
  if (!root.contains("objects")) return filter.dump();
  const json& objects = root["objects"];
  if (!objects.is_object()) Fail(file, "objects must be an object of obj_id → statuses, found " + std::string(TypeName(objects)));
  auto frame_in = [&](const json& value, const std::string& what) {
    if (!value.is_number_integer()) Fail(file, what + " must be a frame index, found " + TypeName(value));
    const int64_t frame = value.get<int64_t>();
    if (frame < 0 || frame >= num_frames)
      Fail(file, what + " is frame " + std::to_string(frame) + ", outside 0.." + std::to_string(num_frames - 1) +
                     " (num_frames " + std::to_string(num_frames) + " in demo.json)");
    return static_cast<int>(frame);
  };
  for (const auto& item : objects.items()) {
    // Named, not bound: the lambdas below use them (C++17 lambdas cannot capture structured bindings).
    const std::string& key = item.key();
    const json& entry = item.value();
    const std::string context = "objects." + Quoted(key);
    if (!IsCanonicalDecimal(key, 9)) Fail(file, context + " is not an obj_id (decimal digits without sign or leading zeros)");
    const int obj_id = static_cast<int>(std::strtol(key.c_str(), nullptr, 10));
    ObjectTrack* track = domain.FindObjectById(obj_id) ? tracks.Find(obj_id) : nullptr;
    if (track == nullptr) Fail(file, context + ": unknown obj_id (not in domain.json)");
    if (!entry.is_object()) Fail(file, context + " must be an object, found " + std::string(TypeName(entry)));
    // "interpolated" and "corrected": inclusive frame ranges, each frame with a pose in the pose file.
    const auto for_each_frame = [&](const char* key, const auto& apply) {
      if (!entry.contains(key)) return;
      const json& ranges = entry[key];
      if (!ranges.is_array()) Fail(file, context + "." + key + " must be an array of [first, last] frames");
      for (size_t i = 0; i < ranges.size(); ++i) {
        const std::string where = context + "." + key + "[" + std::to_string(i) + "]";
        if (!ranges[i].is_array() || ranges[i].size() != 2) Fail(file, where + " must be [first, last]");
        const int first = frame_in(ranges[i][0], where + "[0]"), last = frame_in(ranges[i][1], where + "[1]");
        if (first > last) Fail(file, where + ": first frame " + std::to_string(first) + " is after last " + std::to_string(last));
        for (int frame = first; frame <= last; ++frame) {
          PoseSample& sample = track->samples[static_cast<size_t>(frame)];
          if (!sample.known()) Fail(file, where + ": frame " + std::to_string(frame) + " has no pose in " + pose_file);
          apply(sample);
        }
      }
    };
    for_each_frame("interpolated", [](PoseSample& sample) {
      sample.status = PoseStatus::kInterpolated;
      sample.score = 0.0;  // as reasoning/tracks.h fills interpolated poses
    });
    // Set or interpolated by hand (motive pose set, pose interpolate).
    for_each_frame("corrected", [](PoseSample& sample) { sample.corrected = true; });
    if (entry.contains("rejected")) {
      const json& list = entry["rejected"];
      if (!list.is_array()) Fail(file, context + ".rejected must be an array of observations");
      std::set<int> frames;
      for (size_t i = 0; i < list.size(); ++i) {
        const std::string where = context + ".rejected[" + std::to_string(i) + "]";
        const json& item = list[i];
        RejectedPose rejected;
        rejected.frame = frame_in(Require(item, "frame", file, where), where + ".frame");
        if (!frames.insert(rejected.frame).second)
          Fail(file, where + ": frame " + std::to_string(rejected.frame) + " is listed twice");
        if (track->samples[static_cast<size_t>(rejected.frame)].status == PoseStatus::kObserved)
          Fail(file, where + ": frame " + std::to_string(rejected.frame) + " also has an observed pose in " + pose_file);
        const auto R = Numbers(Require(item, "cam_R_m2c", file, where), 9, file, where, "cam_R_m2c");
        const auto t = Bounded(Numbers(Require(item, "cam_t_m2c", file, where), 3, file, where, "cam_t_m2c"),
                               kMaxCoordinateMm, "mm", file, where, "cam_t_m2c");
        rejected.X_WO = camera.At(rejected.frame).X_CW.inverse() * Pose(Rotation(R, file, where, "cam_R_m2c"), t);
        rejected.score = Number(Require(item, "score", file, where), file, where + ".score");
        rejected.reason = String(Require(item, "reason", file, where), file, where + ".reason");
        track->rejected.push_back(std::move(rejected));
      }
      std::sort(track->rejected.begin(), track->rejected.end(),
                [](const RejectedPose& a, const RejectedPose& b) { return a.frame < b.frame; });
    }
  }
  return filter.dump();
}

namespace {

/// The fields of a scene's entry in demos.json (demo.json's, and a static camera pose).
const char* const kDemoEntryKeys[] = {"fps", "num_frames", "task", "goal", "blocking_object", "video",
                                      "cam_R_w2c", "cam_t_w2c"};
const char* const kDemoEntryKeyList =
    "fps, num_frames, task, goal, blocking_object, video, cam_R_w2c and cam_t_w2c";

}  // namespace

void ReadDemosFile(const fs::path& path, const std::vector<std::string>& demo_ids, DatasetLayout* layout) {
  const std::string& file = layout->demos_file;
  try {
    const json root = ParseJson(ReadText(path, file), file);
    if (!root.is_object())
      Fail(file, "expected an object of scene → {fps, task, goal, ...}, found " + std::string(TypeName(root)));
    std::map<long long, std::string> by_number;  // "48" names test/000048
    for (const auto& id : demo_ids) {
      long long number = 0;
      if (IntegerProblem(id, &number).empty() && number >= 0) by_number.emplace(number, id);
    }
    std::map<std::string, DatasetLayout::DemoEntry> entries;
    for (const auto& [key, entry] : root.items()) {
      std::string id;
      long long number = 0;
      if (std::binary_search(demo_ids.begin(), demo_ids.end(), key)) id = key;
      else if (IntegerProblem(key, &number).empty() && by_number.count(number)) id = by_number[number];
      if (id.empty())
        Fail(file, "scene " + Quoted(key) + " is not a scene of " + layout->demos + "/ (no folder " + layout->demos +
                       "/" + key + ")");
      if (const auto it = entries.find(id); it != entries.end())
        Fail(file, Quoted(it->second.key) + " and " + Quoted(key) + " both name scene " + layout->demos + "/" + id);
      const std::string context = "scene " + Quoted(key);
      if (!entry.is_object())
        Fail(file, context + ": expected an object of the scene's fields (" + kDemoEntryKeyList + "), found " +
                       TypeName(entry));
      for (const auto& [field, value] : entry.items()) {
        (void)value;
        if (std::find(std::begin(kDemoEntryKeys), std::end(kDemoEntryKeys), field) == std::end(kDemoEntryKeys))
          Fail(file, context + ": unknown key " + Quoted(field) + " (a scene's entry has " + kDemoEntryKeyList + ")");
      }
      entries[id] = {key, entry.dump()};
    }
    layout->demo_entries = std::move(entries);
  } catch (const fs::filesystem_error& e) {
    Fail(file, "cannot be read: " + e.code().message());
  }
}

namespace {

/// The highest frame key of a BOP scene file ("17": 17), -1 without any; keys
/// that are no frame index are left to the parser's message.
int HighestFrameKey(const std::string& text, const std::string& file) {
  const json root = ParseJson(text, file);
  if (!root.is_object()) return -1;
  long highest = -1;
  std::string highest_key;
  for (const auto& [key, value] : root.items()) {
    (void)value;
    if (!IsCanonicalDecimal(key, 9)) continue;
    const long frame = std::strtol(key.c_str(), nullptr, 10);
    if (frame > highest) highest = frame, highest_key = key;
  }
  // Frames are held densely (ParseDemoJson's bound on num_frames).
  if (highest >= 1'000'000) Fail(file, "frame \"" + highest_key + "\" is beyond the 1000000 frames a demo may have");
  return static_cast<int>(highest);
}

}  // namespace

DemoBundle ReadDemoBundle(const fs::path& root, const std::string& demo_id, const Domain& domain, PoseSource source,
                          const DatasetResults* results, const DatasetLayout& layout) {
  return Guarded(root, [&] { return ReadDemoBundleUnguarded(root, demo_id, domain, source, results, layout); });
}

namespace {

/// BOP: why the scene's rgb/ (`folder`, named `name`) is no image sequence of
/// `num_frames` frames, 000000.png on (frames are im_ids); empty when it is one.
std::string BopImagesProblem(const fs::path& folder, const std::string& name, int num_frames) {
  std::set<long> frames;
  int png = 0, jpg = 0;
  for (const auto& item : fs::directory_iterator(folder)) {
    const std::string extension = item.path().extension().string();
    const std::string stem = item.path().stem().string();
    if (extension == ".jpg" || extension == ".jpeg") ++jpg;
    if (extension != ".png") continue;
    ++png;
    if (stem.size() == 6 && std::all_of(stem.begin(), stem.end(), [](char c) { return c >= '0' && c <= '9'; }))
      frames.insert(std::strtol(stem.c_str(), nullptr, 10));
  }
  if (png == 0 && jpg > 0)
    return name + " holds .jpg images: imported without video (an image sequence is PNG: 000000.png, 000001.png, ...)";
  const bool every = png == num_frames && static_cast<int>(frames.size()) == num_frames &&
                     (frames.empty() || (*frames.begin() == 0 && *frames.rbegin() == num_frames - 1));
  if (every) return {};
  std::string range;
  if (!frames.empty()) range = " (im_ids " + std::to_string(*frames.begin()) + ".." + std::to_string(*frames.rbegin()) + ")";
  return name + " has images for " + std::to_string(frames.size()) + " of " + std::to_string(num_frames) + " frames" +
         range + ": imported without video (an image sequence has one image a frame, 000000.png on)";
}

}  // namespace

namespace {

/// BOP: what a scene folder's demo.json would say, from its entry of
/// demos.json with the defaults (fps 30; num_frames past the highest im_id of
/// scene_camera.json, and of scene_gt.json when it gives the poses), checked
/// as demo.json is.
struct BopScene {
  DemoInfo info;
  std::string entry_text;   ///< the entry with its defaults, hashed for the demo
  std::string camera_text;  ///< scene_camera.json
  std::string frames_from;  ///< where num_frames comes from, for messages
  std::string metadata_file;  ///< the entry in messages: `demos.json: scene "48"`
  std::optional<std::string> gt_text;  ///< scene_gt.json, read once, when it gives the poses
  SceneCameraRules camera_rules;  ///< sparse; the entry's static camera pose
};

BopScene ReadBopScene(const fs::path& root, const std::string& demo_id, const Domain& domain, PoseSource source,
                      const DatasetLayout& layout) {
  const std::string prefix = layout.demos + "/" + demo_id + "/";
  BopScene scene;
  const auto found = layout.demo_entries.find(demo_id);
  json entry = found != layout.demo_entries.end() ? json::parse(found->second.json) : json::object();
  const std::string entry_name = (layout.demos_file.empty() ? std::string("demos.json") : layout.demos_file) +
                                 ": scene " + Quoted(found != layout.demo_entries.end() ? found->second.key : demo_id);
  const std::string camera_file = prefix + "scene_camera.json";
  scene.camera_text = ReadText(RequiredFile(root, camera_file), camera_file);
  // Frames are im_ids: num_frames exceeds the highest one of the files read.
  int highest = HighestFrameKey(scene.camera_text, camera_file);
  std::string highest_file = camera_file;
  if (source == PoseSource::kGroundTruth) {
    if (const auto gt_path = OptionalFile(root, prefix + "scene_gt.json")) {
      scene.gt_text = ReadText(*gt_path, prefix + "scene_gt.json");
      const int gt_highest = HighestFrameKey(*scene.gt_text, prefix + "scene_gt.json");
      if (gt_highest > highest) highest = gt_highest, highest_file = prefix + "scene_gt.json";
    }
  }
  if (!entry.contains("num_frames")) {
    entry["num_frames"] = std::max(highest + 1, 1);
    scene.frames_from = camera_file + ": im_ids up to " + std::to_string(highest);
  } else {
    const json& given = entry["num_frames"];
    if (given.is_number_integer() && given.get<int64_t>() >= 1 && given.get<int64_t>() <= highest)
      Fail(entry_name, "num_frames " + given.dump() + " leaves out frame \"" + std::to_string(highest) + "\" of " +
                           highest_file + " (frames are im_ids: num_frames must exceed the highest)");
    scene.frames_from = entry_name + ": num_frames " + given.dump();
  }
  if (!entry.contains("fps")) entry["fps"] = kBopDefaultFps;
  if (entry.contains("cam_R_w2c") || entry.contains("cam_t_w2c")) {
    // A static camera's pose in the table frame, for a scene_camera.json without one (BOP's usual case).
    const auto R = Numbers(Require(entry, "cam_R_w2c", entry_name, ""), 9, entry_name, "", "cam_R_w2c");
    const auto t = Bounded(Numbers(Require(entry, "cam_t_w2c", entry_name, ""), 3, entry_name, "", "cam_t_w2c"),
                           kMaxCoordinateMm, "mm", entry_name, "", "cam_t_w2c");
    scene.camera_rules.static_X_CW = Pose(Rotation(R, entry_name, "", "cam_R_w2c"), t);
    scene.camera_rules.static_from = entry_name;
  }
  scene.camera_rules.sparse = true;
  scene.metadata_file = entry_name;
  scene.entry_text = entry.dump();
  entry.erase("cam_R_w2c");
  entry.erase("cam_t_w2c");
  scene.info = ParseDemoJson(entry.dump(), entry_name, demo_id, &domain);
  return scene;
}

}  // namespace

static DemoBundle ReadDemoBundleUnguarded(const fs::path& root, const std::string& demo_id, const Domain& domain,
                                          PoseSource source, const DatasetResults* results,
                                          const DatasetLayout& layout) {
  const fs::path folder = root / layout.demos / demo_id;
  const std::string prefix = layout.demos + "/" + demo_id + "/";
  DemoBundle bundle;
  Sha256 hash;

  DemoInfo info;
  std::string camera_text;
  std::string frames_from;  // where num_frames comes from, for a results file's im_id beyond it
  SceneCameraRules camera_rules;
  std::vector<bool> listed;  // BOP, a moving camera: the frames scene_camera.json lists
  std::optional<std::string> gt_text;  // BOP: scene_gt.json, read once
  std::string metadata_file = prefix + "demo.json";  // BOP: demos.json's entry, e.g. `demos.json: scene "48"`
  if (!layout.bop) {
    const std::string demo_text = ReadText(RequiredFile(root, prefix + "demo.json"), prefix + "demo.json");
    hash.Update(demo_text);
    info = ParseDemoJson(demo_text, prefix + "demo.json", demo_id, &domain);
    camera_text = ReadText(RequiredFile(root, prefix + "scene_camera.json"), prefix + "scene_camera.json");
    hash.Update(camera_text);
    frames_from = prefix + "demo.json: num_frames " + std::to_string(info.num_frames);
  } else {
    BopScene scene = ReadBopScene(root, demo_id, domain, source, layout);
    hash.Update(scene.entry_text);
    hash.Update(scene.camera_text);
    info = std::move(scene.info);
    camera_text = std::move(scene.camera_text);
    frames_from = std::move(scene.frames_from);
    metadata_file = std::move(scene.metadata_file);
    gt_text = std::move(scene.gt_text);
    camera_rules = std::move(scene.camera_rules);
    camera_rules.listed = &listed;
  }
  bundle.camera = ParseSceneCamera(camera_text, prefix + "scene_camera.json", info.num_frames, camera_rules);

  // The video first: where there is one, its frame count must match num_frames before anything sized
  // by num_frames is allocated (poses and tracks are dense: a 30-frame demo saying num_frames 1000000
  // took 10 s and 1.1 GB). Hashed after the poses, in the order of earlier versions.
  // Video: demo.json's "video", else rgb.mp4, else rgb/ frames.
  std::string video_file = info.video;
  if (video_file.empty() && Inspect(folder / "rgb.mp4", prefix + "rgb.mp4") != Entry::kAbsent) video_file = "rgb.mp4";
  if (video_file.empty() && Inspect(folder / "rgb", prefix + "rgb") == Entry::kFolder) {
    // BOP: rgb/ names its images by im_id; a subsampled split has some frames only, and no video then.
    if (layout.bop) bundle.video_note = BopImagesProblem(folder / "rgb", prefix + "rgb/", info.num_frames);
    if (bundle.video_note.empty()) video_file = "rgb";
  }
  int width = 0, height = 0;
  if (!video_file.empty()) {
    const std::string file = prefix + video_file;
    // A path that leaves the folder by its words is refused as such before anything is looked at there.
    if (!info.video.empty()) {
      const fs::path lexical = (folder / info.video).lexically_normal();
      const fs::path base = folder.lexically_normal();
      const auto mismatch = std::mismatch(base.begin(), base.end(), lexical.begin(), lexical.end());
      if (fs::path(info.video).is_absolute())
        Fail(metadata_file, "video \"" + info.video + "\" is absolute; it must be relative to its folder");
      if (mismatch.first != base.end() && !mismatch.first->empty())
        Fail(metadata_file, "video \"" + info.video + "\" leaves its folder");
    }
    // Before InsideFolder resolves links: a dangling link is named as one, a loop does not throw there.
    std::string kind;
    const Entry entry = Inspect(folder / video_file, file, &kind);
    if (entry == Entry::kAbsent) Fail(file, "video is missing");
    if (entry == Entry::kOther) Fail(file, "not a regular file (" + kind + ")");
    const fs::path path = InsideFolder(folder, video_file, metadata_file, "video");
    VideoRecord video;
    video.path = path.string();
    if (entry == Entry::kFolder) {
      // An image sequence rgb/000000.png ...: export and render read its frames in order.
      int count = 0;
      for (const auto& item : fs::directory_iterator(path))
        if (item.path().extension() == ".png") ++count;  // only PNG frames are read (FORMATS.md)
      video.frame_count = count;
      video.codec = "images";
      video.fps = info.fps;
      if (InspectFile(path / "000000.png", file + "/000000.png") == Entry::kAbsent)
        Fail(file, "image sequence does not open (expected 000000.png, 000001.png, ...)");
      cv::Mat first;
      try {
        first = ReadPng((path / "000000.png").string());
      } catch (const std::runtime_error&) {
        Fail(file, "image sequence does not open (expected 000000.png, 000001.png, ...)");
      }
      video.width = first.cols;
      video.height = first.rows;
      video.sha256 = Sha256Hex(std::to_string(count));
    } else {
      VideoInfo probe;
      try {
        probe = ProbeVideo(path.string());
      } catch (const std::runtime_error& e) {
        // e.what() begins with the absolute path; the message names the bundle's file.
        std::string why = e.what();
        const std::string absolute = path.string() + ": ";
        if (why.rfind(absolute, 0) == 0) why = why.substr(absolute.size());
        Fail(file, why);
      }
      video.frame_count = probe.frame_count;
      video.fps = probe.fps;
      video.width = probe.width;
      video.height = probe.height;
      video.codec = probe.codec;
      video.sha256 = Sha256OfFile(path.string());
      if (video.width <= 0 || video.height <= 0) Fail(file, "video has no frames of a known size");
    }
    if (video.frame_count != info.num_frames)
      Fail(file, "video has " + std::to_string(video.frame_count) + " frames, " +
                     (layout.bop ? frames_from : "demo.json says num_frames " + std::to_string(info.num_frames)));
    width = video.width;
    height = video.height;
    bundle.video = video;
  }

  // Present means a regular file (or a link to one): a dangling scene_gt.json link is an error, not a
  // silent fallback to the tracker's poses.csv.
  const auto gt_path = OptionalFile(root, prefix + "scene_gt.json");
  const auto csv_path = OptionalFile(root, prefix + "poses.csv");
  const bool has_gt = gt_path.has_value();
  const bool has_csv = csv_path.has_value();
  const bool use_results = source == PoseSource::kResultsFile;
  bool use_csv = source == PoseSource::kTrackerCsv || use_results;
  if (!use_csv && !has_gt && has_csv) use_csv = true;  // only tracker output: use it
  CameraFramePoses poses;
  FrameScores scores;
  if (use_results) {
    if (results == nullptr) throw std::logic_error("ReadDemoBundle: PoseSource::kResultsFile without results");
    poses.resize(static_cast<size_t>(info.num_frames));
    scores.resize(static_cast<size_t>(info.num_frames));
    hash.Update("results");
    const auto it = results->scenes.find(demo_id);
    if (it != results->scenes.end()) {
      const SceneResults& scene = it->second;
      if (scene.max_im_id >= info.num_frames)
        Fail(results->file, "line " + std::to_string(scene.max_im_line) + ": " +
                                OutsideFrames(std::to_string(scene.max_im_id), info.num_frames) + " (" +
                                frames_from + ")");
      hash.Update(scene.sha256);
      for (const auto& [key, best] : scene.best) {
        poses[static_cast<size_t>(key.first)][key.second] = best.second;
        scores[static_cast<size_t>(key.first)][key.second] = best.first;
      }
    }
  } else if (use_csv) {
    const std::string text = ReadText(csv_path ? *csv_path : RequiredFile(root, prefix + "poses.csv"), prefix + "poses.csv");
    hash.Update("csv");
    hash.Update(text);
    char* end = nullptr;
    const long scene_id = std::strtol(demo_id.c_str(), &end, 10);
    if (demo_id.empty() || *end != '\0')
      Fail(prefix + "poses.csv", "the demo folder name \"" + demo_id + "\" is not a number, so no scene_id can match it");
    poses = ParsePosesCsv(text, prefix + "poses.csv", info.num_frames, domain, scene_id, &scores);
  } else {
    const std::string text =
        gt_text ? *gt_text
                : ReadText(gt_path ? *gt_path : RequiredFile(root, prefix + "scene_gt.json"), prefix + "scene_gt.json");
    hash.Update("gt");
    hash.Update(text);
    poses = ParseSceneGt(text, prefix + "scene_gt.json", info.num_frames, domain);
  }
  if (bundle.camera.frames.size() > 1 && !listed.empty()) {
    // BOP, a moving camera: a frame's poses are in its own camera's frame, which must be listed.
    for (size_t frame = 0; frame < poses.size(); ++frame) {
      if (poses[frame].empty() || listed[frame]) continue;
      const std::string im_id = std::to_string(frame);
      const std::string where = use_results ? results->file + ": scene_id " + demo_id + ", im_id " + im_id
                                : use_csv   ? prefix + "poses.csv: im_id " + im_id
                                            : prefix + "scene_gt.json: frame \"" + im_id + "\"";
      throw BundleError(OneLine(where + " has poses, but " + prefix + "scene_camera.json does not list frame \"" +
                                    im_id + "\" (the camera moves: each frame with poses needs its camera)",
                                kMaxMessageBytes));
    }
  }
  bundle.tracks = ToWorldTracks(poses, use_csv ? &scores : nullptr, bundle.camera, domain, info.fps);
  // The statuses an exporting project gave its poses (export bop): they
  // describe this folder's own pose files, not a results file's rows.
  if (!use_results) {
    if (const auto status_path = OptionalFile(root, prefix + "pose_status.json")) {
      const std::string file = prefix + "pose_status.json";
      const std::string text = ReadText(*status_path, file);
      hash.Update("pose_status");
      hash.Update(text);
      bundle.given_track_filter_json = ApplyPoseStatusJson(text, file, bundle.camera, domain,
                                                           use_csv ? "poses.csv" : "scene_gt.json", bundle.tracks);
      bundle.statuses_given = true;
    }
  }
  if (bundle.video) {
    hash.Update(bundle.video->sha256);
    info.video = video_file;
  }

  if (width == 0) {
    if (const auto camera_path = OptionalFile(root, "camera.json")) {
      const json camera = ParseJson(ReadText(*camera_path, "camera.json"), "camera.json");
      width = ImageSide(camera, "width");
      height = ImageSide(camera, "height");
    }
  }
  if (width == 0) {
    // FORMATS.md: without a video or camera.json the image is 2·cx × 2·cy.
    const auto& K = bundle.camera.frames.front().K;
    const double w = 2 * K(0, 2), h = 2 * K(1, 2);
    if (!(std::lround(w) >= 1 && std::lround(w) <= kMaxImageSide && std::lround(h) >= 1 &&
          std::lround(h) <= kMaxImageSide))
      Fail(prefix + "scene_camera.json",
           "frame \"0\": cam_K's cx " + FormatNumber(K(0, 2)) + " and cy " + FormatNumber(K(1, 2)) +
               " make an image of 2·cx × 2·cy = " + FormatNumber(w) + " × " + FormatNumber(h) +
               " pixels, expected 1.." + std::to_string(kMaxImageSide) +
               " each (the image size comes from cam_K without a video or camera.json)");
    width = static_cast<int>(std::lround(w));
    height = static_cast<int>(std::lround(h));
  }
  bundle.camera.width = width;
  bundle.camera.height = height;

  bundle.record.info = std::move(info);
  bundle.record.width = width;
  bundle.record.height = height;
  bundle.record.pose_source = use_csv ? "csv" : "gt";
  bundle.record.source_sha256 = hash.HexDigest();
  return bundle;
}

}  // namespace motive
