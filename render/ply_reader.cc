#include "render/ply_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <tuple>
#include <vector>

namespace motive {
namespace {

enum class PlyFormat { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

enum class ScalarType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

struct TypeName {
  std::string_view name;
  ScalarType type;
};

// Both spellings of each type: PLY's original names and the sized ones.
constexpr TypeName kTypeNames[] = {
    {"char", ScalarType::kInt8},      {"int8", ScalarType::kInt8},       {"uchar", ScalarType::kUint8},
    {"uint8", ScalarType::kUint8},    {"short", ScalarType::kInt16},     {"int16", ScalarType::kInt16},
    {"ushort", ScalarType::kUint16},  {"uint16", ScalarType::kUint16},   {"int", ScalarType::kInt32},
    {"int32", ScalarType::kInt32},    {"uint", ScalarType::kUint32},     {"uint32", ScalarType::kUint32},
    {"float", ScalarType::kFloat32},  {"float32", ScalarType::kFloat32}, {"double", ScalarType::kFloat64},
    {"float64", ScalarType::kFloat64}};

std::size_t SizeOf(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUint8:
      return 1;
    case ScalarType::kInt16:
    case ScalarType::kUint16:
      return 2;
    case ScalarType::kInt32:
    case ScalarType::kUint32:
    case ScalarType::kFloat32:
      return 4;
    case ScalarType::kFloat64:
      return 8;
  }
  return 8;
}

bool IsInteger(ScalarType type) { return type != ScalarType::kFloat32 && type != ScalarType::kFloat64; }

// The range of an integer type.
std::int64_t MinOf(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
      return std::numeric_limits<std::int8_t>::min();
    case ScalarType::kInt16:
      return std::numeric_limits<std::int16_t>::min();
    case ScalarType::kInt32:
      return std::numeric_limits<std::int32_t>::min();
    default:
      return 0;
  }
}

std::int64_t MaxOf(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
      return std::numeric_limits<std::int8_t>::max();
    case ScalarType::kUint8:
      return std::numeric_limits<std::uint8_t>::max();
    case ScalarType::kInt16:
      return std::numeric_limits<std::int16_t>::max();
    case ScalarType::kUint16:
      return std::numeric_limits<std::uint16_t>::max();
    case ScalarType::kInt32:
      return std::numeric_limits<std::int32_t>::max();
    default:
      return std::numeric_limits<std::uint32_t>::max();
  }
}

struct Property {
  std::string name;
  int line = 0;                // of the header, for messages
  bool is_list = false;
  ScalarType type{};           // the value's, or a list's items'
  ScalarType count_type{};     // a list's count
  std::string type_name;       // as the header spells them, for messages
  std::string count_type_name;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  int line = 0;
  std::vector<Property> properties;
};

struct Header {
  PlyFormat format = PlyFormat::kAscii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;  ///< the first byte after the end_header line
  int body_line = 0;            ///< the line number of that byte (ASCII)
};

// Where the vertex positions and the faces' corners are.
struct MeshLayout {
  int vertex_element = -1;
  int x = -1, y = -1, z = -1;  // property indices in the vertex element
  int face_element = -1;       // -1: the file has no faces
  int indices = -1;            // the index list in the face element
};

bool IsLineBlank(char c) { return c == ' ' || c == '\t'; }
bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }

std::string Quoted(std::string_view text) { return "'" + PrintableExcerpt(text) + "'"; }

// `line` without a trailing CR and blanks.
std::string_view TrimEnd(std::string_view line) {
  while (!line.empty() && (line.back() == '\r' || IsLineBlank(line.back()))) line.remove_suffix(1);
  return line;
}

bool IsMagicLine(std::string_view line) { return TrimEnd(line) == "ply"; }

std::vector<std::string_view> SplitWords(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && IsLineBlank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !IsLineBlank(line[i])) ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

// A header count: decimal digits only, up to 2^64 - 1.
bool ParseCount(std::string_view word, std::uint64_t* count) {
  if (word.empty()) return false;
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), *count);
  return error == std::errc() && end == word.data() + word.size() && word[0] != '-' && word[0] != '+';
}

bool LookUpType(std::string_view name, ScalarType* type) {
  for (const auto& entry : kTypeNames)
    if (entry.name == name) {
      *type = entry.type;
      return true;
    }
  return false;
}

std::uint64_t SaturatingMultiply(std::uint64_t a, std::uint64_t b) {
  if (a != 0 && b > std::numeric_limits<std::uint64_t>::max() / a) return std::numeric_limits<std::uint64_t>::max();
  return a * b;
}

std::uint64_t SaturatingAdd(std::uint64_t a, std::uint64_t b) {
  return b > std::numeric_limits<std::uint64_t>::max() - a ? std::numeric_limits<std::uint64_t>::max() : a + b;
}

// ---------------------------------------------------------------------------
// The header.

Header ReadHeader(std::string_view bytes, const std::string& file) {
  const std::string_view window = bytes.substr(0, kMaxPlyHeaderBytes);
  Header header;
  bool have_format = false;
  std::set<std::string, std::less<>> property_names;  // of the current element
  std::size_t pos = 0;
  for (int line_number = 1;; ++line_number) {
    const std::size_t end = window.find('\n', pos);
    if (end == std::string_view::npos) {
      if (bytes.size() <= kMaxPlyHeaderBytes) ThrowMeshError(file, "the file ends inside its header, before end_header");
      ThrowMeshError(file, "no end_header line in the first " + std::to_string(kMaxPlyHeaderBytes / 1024) +
                               " KiB: the header does not end");
    }
    const std::string_view line = TrimEnd(window.substr(pos, end - pos));
    pos = end + 1;
    const std::string at = "line " + std::to_string(line_number) + ": ";
    if (line_number == 1) {
      if (!IsMagicLine(line)) ThrowMeshError(file, "not a PLY file: its first line is " + Quoted(line) + ", not 'ply'");
      continue;
    }
    const std::vector<std::string_view> words = SplitWords(line);
    if (words.empty()) continue;
    const std::string_view keyword = words[0];
    if (keyword == "comment" || keyword == "obj_info") continue;

    if (!have_format) {
      if (keyword != "format") ThrowMeshError(file, at + "expected the format line, found " + Quoted(line));
      if (words.size() != 3)
        ThrowMeshError(file, at + "expected 'format ascii|binary_little_endian|binary_big_endian 1.0', found " +
                                 Quoted(line));
      if (words[1] == "ascii") {
        header.format = PlyFormat::kAscii;
      } else if (words[1] == "binary_little_endian") {
        header.format = PlyFormat::kBinaryLittleEndian;
      } else if (words[1] == "binary_big_endian") {
        header.format = PlyFormat::kBinaryBigEndian;
      } else {
        ThrowMeshError(file, at + "unknown format " + Quoted(words[1]) +
                                 " (expected ascii, binary_little_endian or binary_big_endian)");
      }
      if (words[2] != "1.0") ThrowMeshError(file, at + "PLY version " + Quoted(words[2]) + " is not supported (only 1.0)");
      have_format = true;
    } else if (keyword == "format") {
      ThrowMeshError(file, at + "a second format line");
    } else if (keyword == "element") {
      if (words.size() != 3) ThrowMeshError(file, at + "expected 'element NAME COUNT', found " + Quoted(line));
      Element element;
      element.name = std::string(words[1]);
      element.line = line_number;
      if (!ParseCount(words[2], &element.count))
        ThrowMeshError(file, at + "the count of element " + Quoted(words[1]) + " is " + Quoted(words[2]) +
                                 ", not an integer from 0 to 2^64-1");
      if (element.name == "vertex" || element.name == "face")
        for (const Element& before : header.elements)
          if (before.name == element.name) ThrowMeshError(file, at + "a second element " + Quoted(element.name));
      header.elements.push_back(std::move(element));
      property_names.clear();
    } else if (keyword == "property") {
      if (header.elements.empty()) ThrowMeshError(file, at + "a property before any element");
      Property property;
      property.line = line_number;
      std::string_view name;
      if (words.size() >= 2 && words[1] == "list") {
        if (words.size() != 5)
          ThrowMeshError(file, at + "expected 'property list COUNT_TYPE TYPE NAME', found " + Quoted(line));
        property.is_list = true;
        property.count_type_name = std::string(words[2]);
        property.type_name = std::string(words[3]);
        name = words[4];
        if (!LookUpType(words[2], &property.count_type))
          ThrowMeshError(file, at + "unknown type " + Quoted(words[2]) + " (the count type of list " + Quoted(name) + ")");
      } else {
        if (words.size() != 3) ThrowMeshError(file, at + "expected 'property TYPE NAME', found " + Quoted(line));
        property.type_name = std::string(words[1]);
        name = words[2];
      }
      if (!LookUpType(property.type_name, &property.type))
        ThrowMeshError(file, at + "unknown type " + Quoted(property.type_name) + " (of property " + Quoted(name) + ")");
      Element& element = header.elements.back();
      if (!property_names.insert(std::string(name)).second)
        ThrowMeshError(file, at + "element " + Quoted(element.name) + " has a second property " + Quoted(name));
      property.name = std::string(name);
      element.properties.push_back(std::move(property));
    } else if (keyword == "end_header") {
      if (words.size() != 1) ThrowMeshError(file, at + "expected 'end_header', found " + Quoted(line));
      header.body_offset = pos;
      header.body_line = line_number + 1;
      return header;
    } else {
      ThrowMeshError(file, at + "expected comment, element, property or end_header, found " + Quoted(line));
    }
  }
}

// Checks what the header declares against what this reader needs, and finds
// the coordinates and the faces' corners.
MeshLayout FindLayout(const Header& header, const std::string& file) {
  MeshLayout layout;
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const Element& element = header.elements[e];
    for (const Property& property : element.properties) {
      // Even a list we skip needs its counts read.
      if (property.is_list && !IsInteger(property.count_type))
        ThrowMeshError(file, "line " + std::to_string(property.line) + ": list " + Quoted(property.name) +
                                 " of element " + Quoted(element.name) + " has count type " +
                                 Quoted(property.count_type_name) + ", not an integer type");
    }
    if (element.name == "vertex") layout.vertex_element = static_cast<int>(e);
    if (element.name == "face") layout.face_element = static_cast<int>(e);
  }
  if (layout.vertex_element < 0) ThrowMeshError(file, "the header declares no vertex element");
  const Element& vertices = header.elements[static_cast<std::size_t>(layout.vertex_element)];
  for (int* axis : {&layout.x, &layout.y, &layout.z}) {
    const char* name = axis == &layout.x ? "x" : axis == &layout.y ? "y" : "z";
    for (std::size_t p = 0; p < vertices.properties.size(); ++p)
      if (vertices.properties[p].name == name) *axis = static_cast<int>(p);
    if (*axis < 0) ThrowMeshError(file, "element 'vertex' has no property " + Quoted(name));
    const Property& property = vertices.properties[static_cast<std::size_t>(*axis)];
    if (property.is_list)
      ThrowMeshError(file, "line " + std::to_string(property.line) + ": vertex property " + Quoted(name) +
                               " is a list, not a number");
  }
  if (vertices.count > kMaxMeshVertices)
    ThrowMeshError(file, "line " + std::to_string(vertices.line) + ": " + std::to_string(vertices.count) +
                             " vertices are more than the " + std::to_string(kMaxMeshVertices) + " a mesh may have");

  if (layout.face_element >= 0) {
    const Element& faces = header.elements[static_cast<std::size_t>(layout.face_element)];
    for (std::size_t p = 0; p < faces.properties.size(); ++p) {
      const Property& property = faces.properties[p];
      if (property.name != "vertex_indices" && property.name != "vertex_index") continue;
      if (layout.indices >= 0)
        ThrowMeshError(file, "line " + std::to_string(property.line) +
                                 ": element 'face' has both vertex_indices and vertex_index");
      if (!property.is_list)
        ThrowMeshError(file, "line " + std::to_string(property.line) + ": face property " + Quoted(property.name) +
                                 " is a number, not a list of vertex indices");
      if (!IsInteger(property.type))
        ThrowMeshError(file, "line " + std::to_string(property.line) + ": list " + Quoted(property.name) +
                                 " of element 'face' has index type " + Quoted(property.type_name) +
                                 ", not an integer type");
      layout.indices = static_cast<int>(p);
    }
    if (layout.indices < 0)
      ThrowMeshError(file, "line " + std::to_string(faces.line) +
                               ": element 'face' has no list vertex_indices (or vertex_index)");
  }
  return layout;
}

// Refuses counts that the bytes after the header cannot hold, before
// anything is allocated or read: in binary each instance takes at least its
// scalars' sizes and its lists' counts; in ASCII each value takes at least
// two bytes (a digit and a separator; the file's last value may lack the
// separator).
void CheckCountsFit(const Header& header, std::size_t body_bytes, const std::string& file) {
  const bool ascii = header.format == PlyFormat::kAscii;
  const std::uint64_t available = ascii ? std::uint64_t{body_bytes} + 1 : std::uint64_t{body_bytes};
  std::uint64_t needed = 0;  // by the elements so far
  for (const Element& element : header.elements) {
    std::uint64_t per_instance = 0;
    for (const Property& property : element.properties)
      per_instance += ascii ? 2 : SizeOf(property.is_list ? property.count_type : property.type);
    const std::uint64_t element_needs = SaturatingMultiply(element.count, per_instance);
    const std::uint64_t before = needed;
    needed = SaturatingAdd(needed, element_needs);
    if (needed <= available) continue;
    const std::uint64_t left = body_bytes > before ? body_bytes - before : 0;
    const std::string need_text = element_needs == std::numeric_limits<std::uint64_t>::max()
                                      ? std::string("more than 2^64")
                                      : "at least " + std::to_string(element_needs);
    ThrowMeshError(file, "line " + std::to_string(element.line) + ": " + std::to_string(element.count) + " " +
                             Quoted(element.name) + " elements need " + need_text + " bytes, but only " +
                             std::to_string(left) + " bytes of the file are left for them");
  }
}

// ---------------------------------------------------------------------------
// The body: ASCII tokens or binary scalars, read in order.

class BodyReader {
 public:
  BodyReader(std::string_view bytes, const Header& header, const std::string& file)
      : body_(bytes.substr(header.body_offset)),
        body_offset_(header.body_offset),
        format_(header.format),
        line_(header.body_line),
        file_(file) {}

  /// Names the element instance now being read, for messages.
  void SetContext(const std::string& element, std::uint64_t index) {
    element_ = &element;
    index_ = index;
  }

  /// One value of a scalar type, as a double. ASCII floats are read as the
  /// nearest float, as binary ones are stored.
  double ReadReal(ScalarType type, const std::string& property) {
    if (IsInteger(type)) return static_cast<double>(ReadInteger(type, property));
    if (format_ == PlyFormat::kAscii) {
      const std::string_view token = PlusLess(NextToken());
      const double wide = ParseDouble(token, property);
      if (type == ScalarType::kFloat64 || !std::isfinite(wide)) return wide;
      if (std::abs(wide) > std::numeric_limits<float>::max())
        Fail("property " + Quoted(property) + " is " + Quoted(token) + ", outside the range of float");
      float value = 0.0f;
      const auto [stop, error] = std::from_chars(token.data(), token.data() + token.size(), value);
      // Below float's range from_chars refuses; the value rounds to (nearly) zero.
      return error == std::errc() && stop == token.data() + token.size() ? value : static_cast<float>(wide);
    }
    const std::uint64_t bits = ReadBits(SizeOf(type));
    if (type == ScalarType::kFloat32) {
      const auto narrow_bits = static_cast<std::uint32_t>(bits);
      float value;
      std::memcpy(&value, &narrow_bits, sizeof(value));
      return value;
    }
    double value;
    std::memcpy(&value, &bits, sizeof(value));
    return value;
  }

  /// One value of an integer type.
  std::int64_t ReadInteger(ScalarType type, const std::string& property) {
    if (format_ == PlyFormat::kAscii) {
      const std::string_view token = PlusLess(NextToken());
      std::int64_t value = 0;
      const char* const end = token.data() + token.size();
      const auto [stop, error] = std::from_chars(token.data(), end, value);
      if (stop != end || (error != std::errc() && error != std::errc::result_out_of_range))
        Fail("property " + Quoted(property) + " is " + Quoted(token) + ", not an integer");
      if (error == std::errc::result_out_of_range || value < MinOf(type) || value > MaxOf(type))
        Fail("property " + Quoted(property) + " is " + Quoted(token) + ", outside the range of its type");
      return value;
    }
    const std::size_t size = SizeOf(type);
    const std::uint64_t bits = ReadBits(size);
    switch (type) {
      case ScalarType::kInt8:
        return static_cast<std::int8_t>(bits);
      case ScalarType::kInt16:
        return static_cast<std::int16_t>(bits);
      case ScalarType::kInt32:
        return static_cast<std::int32_t>(bits);
      default:
        return static_cast<std::int64_t>(bits);
    }
  }

  /// Skips `count` values of `type` (a list's count is checked by ReadListCount).
  void SkipValues(ScalarType type, std::uint64_t count) {
    if (format_ == PlyFormat::kAscii) {
      for (std::uint64_t i = 0; i < count; ++i) NextToken();
    } else {
      const std::uint64_t bytes = SaturatingMultiply(count, SizeOf(type));
      if (bytes > body_.size() - pos_) Fail("the file ends inside it");
      pos_ += static_cast<std::size_t>(bytes);
    }
  }

  /// Reads a list's count and checks that the rest of the file can hold that
  /// many of its values; throws otherwise.
  std::uint64_t ReadListCount(const Property& list) {
    const std::int64_t count = ReadInteger(list.count_type, list.name);
    if (count < 0) Fail("list " + Quoted(list.name) + " has a negative count, " + std::to_string(count));
    const auto unsigned_count = static_cast<std::uint64_t>(count);
    const std::uint64_t left = body_.size() - pos_;
    // ASCII: each value takes a separator and a digit at least.
    const bool fits = format_ == PlyFormat::kAscii ? unsigned_count <= (left + 1) / 2
                                                   : SaturatingMultiply(unsigned_count, SizeOf(list.type)) <= left;
    if (!fits)
      Fail("list " + Quoted(list.name) + " has " + std::to_string(count) +
           " entries, more than the rest of the file holds");
    return unsigned_count;
  }

  /// Throws a MeshError naming the element instance and where it is.
  [[noreturn]] void Fail(const std::string& what) const {
    std::string where = element_ ? *element_ + " " + std::to_string(index_) : std::string("the data");
    where += format_ == PlyFormat::kAscii ? " (line " + std::to_string(token_line_ ? token_line_ : line_) + ")"
                                          : " (byte " + std::to_string(body_offset_ + pos_) + ")";
    ThrowMeshError(file_, where + ": " + what);
  }

 private:
  // The next whitespace-separated word of an ASCII body.
  std::string_view NextToken() {
    while (pos_ < body_.size() && IsSpace(body_[pos_])) {
      if (body_[pos_] == '\n') ++line_;
      ++pos_;
    }
    token_line_ = 0;
    if (pos_ == body_.size()) Fail("the file ends inside it");
    token_line_ = line_;
    const std::size_t start = pos_;
    while (pos_ < body_.size() && !IsSpace(body_[pos_])) ++pos_;
    return body_.substr(start, pos_ - start);
  }

  // from_chars takes no leading '+'; PLY writers may write one.
  static std::string_view PlusLess(std::string_view token) {
    if (token.size() > 1 && token[0] == '+' && token[1] != '-' && token[1] != '+') token.remove_prefix(1);
    return token;
  }

  double ParseDouble(std::string_view token, const std::string& property) const {
    double value = 0.0;
    const char* const end = token.data() + token.size();
    const auto [stop, error] = std::from_chars(token.data(), end, value);
    if (stop != end || (error != std::errc() && error != std::errc::result_out_of_range))
      Fail("property " + Quoted(property) + " is " + Quoted(token) + ", not a number");
    if (error == std::errc::result_out_of_range)
      Fail("property " + Quoted(property) + " is " + Quoted(token) + ", outside the range of double");
    return value;
  }

  // `size` bytes of a binary body as an unsigned integer, in the file's byte order.
  std::uint64_t ReadBits(std::size_t size) {
    if (body_.size() - pos_ < size) Fail("the file ends inside it");
    std::uint64_t bits = 0;
    for (std::size_t i = 0; i < size; ++i) {
      const auto byte = static_cast<std::uint64_t>(static_cast<unsigned char>(body_[pos_ + i]));
      const std::size_t shift = format_ == PlyFormat::kBinaryLittleEndian ? i : size - 1 - i;
      bits |= byte << (8 * shift);
    }
    pos_ += size;
    return bits;
  }

  std::string_view body_;
  std::size_t body_offset_;
  PlyFormat format_;
  std::size_t pos_ = 0;
  int line_;            // the line at pos_ (ASCII)
  int token_line_ = 0;  // the line of the last token read, 0 before the first
  const std::string& file_;
  const std::string* element_ = nullptr;
  std::uint64_t index_ = 0;
};

// Skips one instance of an element whose data this reader does not use.
void SkipInstance(BodyReader& reader, const Element& element) {
  for (const Property& property : element.properties) {
    if (property.is_list) {
      reader.SkipValues(property.type, reader.ReadListCount(property));
    } else {
      reader.SkipValues(property.type, 1);
    }
  }
}

// Splits each quad along the diagonal from its reflex corner, where it has
// one (a concave quad); `quads` are the indices of each quad's first
// triangle, split from corner 0 as (0 1 2) (0 2 3).
void SplitQuadsAtReflexCorners(const std::vector<Eigen::Vector3d>& positions, const std::vector<std::size_t>& quads,
                               std::vector<Eigen::Vector3i>& triangles) {
  for (const std::size_t first : quads) {
    const int corner[4] = {triangles[first][0], triangles[first][1], triangles[first][2], triangles[first + 1][2]};
    Eigen::Vector3d p[4];
    for (int i = 0; i < 4; ++i) p[i] = positions[static_cast<std::size_t>(corner[i])] - positions[corner[0]];
    // Newell's normal: the quad's orientation, whatever its shape.
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) normal += p[i].cross(p[(i + 1) % 4]);
    int start = 0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d turn = (p[i] - p[(i + 3) % 4]).cross(p[(i + 1) % 4] - p[i]);
      if (turn.dot(normal) < 0.0) {
        start = i;
        break;
      }
    }
    if (start == 0) continue;
    triangles[first] = {corner[start], corner[(start + 1) % 4], corner[(start + 2) % 4]};
    triangles[first + 1] = {corner[start], corner[(start + 2) % 4], corner[(start + 3) % 4]};
  }
}

// The mesh of the vertices a face refers to, those at one position merged into
// the first of them, in file order; the triangles renumbered. Sorting, not
// hashing, finds the equal positions: O(n log n) whatever the coordinates.
// In place, with two ints per vertex besides.
TriangleMesh CompactVertices(std::vector<Eigen::Vector3d> positions, const std::vector<bool>& referenced,
                             std::vector<Eigen::Vector3i> triangles) {
  std::vector<int> by_position;
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (referenced[i]) by_position.push_back(static_cast<int>(i));
  const auto less = [&](int a, int b) {
    const Eigen::Vector3d& p = positions[static_cast<std::size_t>(a)];
    const Eigen::Vector3d& q = positions[static_cast<std::size_t>(b)];
    return std::tie(p.x(), p.y(), p.z()) < std::tie(q.x(), q.y(), q.z());
  };
  std::stable_sort(by_position.begin(), by_position.end(), less);  // stable: the first of equals leads

  // index[i]: first the vertex that i merges into (itself or an earlier one) ...
  std::vector<int> index(positions.size(), -1);
  for (std::size_t k = 0; k < by_position.size(); ++k) {
    const auto i = static_cast<std::size_t>(by_position[k]);
    const bool same = k > 0 && positions[static_cast<std::size_t>(by_position[k - 1])] == positions[i];
    index[i] = same ? index[static_cast<std::size_t>(by_position[k - 1])] : by_position[k];
  }
  // ... then, in file order, its number in the mesh: a vertex that merges
  // into an earlier one takes that one's, which is already renumbered.
  std::size_t kept = 0;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (index[i] < 0) continue;
    if (static_cast<std::size_t>(index[i]) == i) {
      positions[kept] = positions[i];  // kept <= i: compacts in place
      index[i] = static_cast<int>(kept++);
    } else {
      index[i] = index[static_cast<std::size_t>(index[i])];
    }
  }
  positions.resize(kept);
  for (auto& triangle : triangles)
    for (int k = 0; k < 3; ++k) triangle[k] = index[static_cast<std::size_t>(triangle[k])];
  TriangleMesh mesh;
  mesh.vertices = std::move(positions);
  mesh.triangles = std::move(triangles);
  return mesh;
}

}  // namespace

bool LooksLikePly(std::string_view bytes) { return IsMagicLine(bytes.substr(0, bytes.find('\n'))); }

TriangleMesh ParsePly(std::string_view bytes, const std::string& file, double scale) {
  if (!std::isfinite(scale) || scale <= 0.0) ThrowMeshError(file, "scale must be a positive finite number");
  const Header header = ReadHeader(bytes, file);
  const MeshLayout layout = FindLayout(header, file);
  CheckCountsFit(header, bytes.size() - header.body_offset, file);

  const Element& vertex_element = header.elements[static_cast<std::size_t>(layout.vertex_element)];
  const auto num_vertices = static_cast<std::size_t>(vertex_element.count);  // checked: at most kMaxMeshVertices
  std::vector<Eigen::Vector3d> positions;
  std::vector<bool> referenced(num_vertices, false);  // by a face; faces may come before the vertices
  std::vector<Eigen::Vector3i> triangles;
  std::vector<std::size_t> quads;  // the first triangle of each quad

  // Per vertex property: 0, 1, 2 for x, y, z, -1 for one skipped.
  std::vector<int> axis_of(vertex_element.properties.size(), -1);
  axis_of[static_cast<std::size_t>(layout.x)] = 0;
  axis_of[static_cast<std::size_t>(layout.y)] = 1;
  axis_of[static_cast<std::size_t>(layout.z)] = 2;

  BodyReader reader(bytes, header, file);
  for (std::size_t e = 0; e < header.elements.size(); ++e) {
    const Element& element = header.elements[e];
    if (element.properties.empty()) continue;  // takes no bytes, whatever its count
    const bool is_vertex = static_cast<int>(e) == layout.vertex_element;
    const bool is_face = static_cast<int>(e) == layout.face_element;
    // The count was checked against the file's size: this reserve is bounded by it.
    if (is_vertex) positions.reserve(num_vertices);
    for (std::uint64_t index = 0; index < element.count; ++index) {
      reader.SetContext(element.name, index);
      if (is_vertex) {
        double xyz[3] = {0.0, 0.0, 0.0};
        for (std::size_t p = 0; p < element.properties.size(); ++p) {
          const Property& property = element.properties[p];
          const int axis = axis_of[p];
          if (axis < 0) {
            reader.SkipValues(property.type, property.is_list ? reader.ReadListCount(property) : 1);
            continue;
          }
          const double value = reader.ReadReal(property.type, property.name);
          if (!std::isfinite(value))
            reader.Fail("coordinate " + property.name + " is " + std::to_string(value) + ", not a finite number");
          double scaled = scale * value;
          if (!std::isfinite(scaled))
            reader.Fail("coordinate " + property.name + " is not finite once scaled by " + std::to_string(scale));
          // +0 for -0, as assimp's node transform made it: the same mesh, to the bit.
          if (scaled == 0.0) scaled = 0.0;
          xyz[axis] = scaled;
        }
        positions.emplace_back(xyz[0], xyz[1], xyz[2]);
      } else if (is_face) {
        for (std::size_t p = 0; p < element.properties.size(); ++p) {
          const Property& property = element.properties[p];
          if (static_cast<int>(p) != layout.indices) {
            reader.SkipValues(property.type, property.is_list ? reader.ReadListCount(property) : 1);
            continue;
          }
          // A fan from the first corner, read as it streams: no per-face storage.
          const std::uint64_t corners = reader.ReadListCount(property);
          int first = -1, previous = -1;
          for (std::uint64_t k = 0; k < corners; ++k) {
            const std::int64_t vertex = reader.ReadInteger(property.type, property.name);
            if (vertex < 0 || static_cast<std::uint64_t>(vertex) >= num_vertices)
              reader.Fail("vertex index " + std::to_string(vertex) + " is out of range (the file has " +
                          std::to_string(num_vertices) + " vertices)");
            const int v = static_cast<int>(vertex);
            // Points and lines make no triangle, but keep their vertices, as assimp did.
            referenced[static_cast<std::size_t>(v)] = true;
            if (k == 0) first = v;
            if (k >= 2) {
              if (triangles.size() == kMaxMeshTriangles)
                reader.Fail("the mesh has more than the " + std::to_string(kMaxMeshTriangles) +
                            " triangles a mesh may have");
              triangles.emplace_back(first, previous, v);
            }
            previous = v;
          }
          if (corners == 4) quads.push_back(triangles.size() - 2);
        }
      } else {
        SkipInstance(reader, element);
      }
    }
  }

  if (layout.face_element < 0) ThrowMeshError(file, "contains no triangles (it has no face element)");
  if (triangles.empty()) ThrowMeshError(file, "contains no triangles");
  SplitQuadsAtReflexCorners(positions, quads, triangles);
  return CompactVertices(std::move(positions), referenced, std::move(triangles));
}

}  // namespace motive
