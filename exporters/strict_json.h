// A strict reader of the plain subset of JSON, for the large files import
// reads (scene_gt.json): no document is built, and whatever it accepts,
// nlohmann::json accepts too, with the same values (a number is what
// nlohmann makes of the same token: strtoll/strtoull for an integer, strtod
// otherwise). Anything else (escapes, non-ASCII text, literals, numbers
// beyond its token length, a locale whose decimal point is not '.') makes it
// refuse: the caller then reads the file with nlohmann::json, whose messages
// say what is wrong. It never says what is wrong itself.
#pragma once

#include <cstdint>
#include <string_view>

namespace motive {

/// A number as nlohmann::json types it.
struct StrictJsonNumber {
  double value = 0.0;     ///< what get<double>() returns
  bool integer = false;   ///< is_number_integer(): no fraction or exponent, in range of a 64-bit integer
  bool fits_int64 = false;  ///< `integer` and within int64_t (get<int64_t>() is `as_int64`)
  int64_t as_int64 = 0;
};

class StrictJsonReader {
 public:
  explicit StrictJsonReader(std::string_view text);

  /// Whitespace, then `c` (one of {}[]:,): consumed and true, else false and nothing consumed but the whitespace.
  bool Consume(char c);
  /// Whitespace, then a string of printable ASCII without escapes: its characters (a view into the text).
  bool String(std::string_view* out);
  /// Whitespace, then a number in JSON's grammar, followed by whitespace or one of ,]}.
  bool Number(StrictJsonNumber* out);
  /// Only whitespace is left.
  bool AtEnd();

 private:
  void SkipSpace();
  const char* p_;
  const char* end_;
  bool decimal_point_ok_;
};

}  // namespace motive
