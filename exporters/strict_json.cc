#include "exporters/strict_json.h"

#include <cerrno>
#include <clocale>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace motive {

namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

}  // namespace

StrictJsonReader::StrictJsonReader(std::string_view text)
    : p_(text.data()),
      end_(text.data() + text.size()),
      // nlohmann::json hands strtod the token with the locale's decimal point in place of '.'; this reader
      // hands it the token as it is, which is the same only where the decimal point is '.'.
      decimal_point_ok_(std::strcmp(std::localeconv()->decimal_point, ".") == 0) {}

void StrictJsonReader::SkipSpace() {
  while (p_ < end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t')) ++p_;
}

bool StrictJsonReader::Consume(char c) {
  SkipSpace();
  if (p_ == end_ || *p_ != c) return false;
  ++p_;
  return true;
}

bool StrictJsonReader::String(std::string_view* out) {
  SkipSpace();
  if (p_ == end_ || *p_ != '"') return false;
  const char* start = ++p_;
  while (p_ < end_ && *p_ != '"') {
    const unsigned char c = static_cast<unsigned char>(*p_);
    if (c < 0x20 || c >= 0x7f || c == '\\') return false;
    ++p_;
  }
  if (p_ == end_) return false;
  *out = std::string_view(start, static_cast<size_t>(p_ - start));
  ++p_;
  return true;
}

bool StrictJsonReader::Number(StrictJsonNumber* out) {
  SkipSpace();
  if (!decimal_point_ok_) return false;
  const char* start = p_;
  const char* q = p_;
  const bool negative = q < end_ && *q == '-';
  if (negative) ++q;
  if (q == end_) return false;
  if (*q == '0') {
    ++q;
  } else if (*q >= '1' && *q <= '9') {
    while (q < end_ && IsDigit(*q)) ++q;
  } else {
    return false;
  }
  bool integer = true;
  if (q < end_ && *q == '.') {
    integer = false;
    ++q;
    if (q == end_ || !IsDigit(*q)) return false;
    while (q < end_ && IsDigit(*q)) ++q;
  }
  if (q < end_ && (*q == 'e' || *q == 'E')) {
    integer = false;
    ++q;
    if (q < end_ && (*q == '+' || *q == '-')) ++q;
    if (q == end_ || !IsDigit(*q)) return false;
    while (q < end_ && IsDigit(*q)) ++q;
  }
  if (q < end_ && !(*q == ' ' || *q == '\n' || *q == '\r' || *q == '\t' || *q == ',' || *q == ']' || *q == '}'))
    return false;
  // The token, NUL-terminated, as nlohmann's lexer hands it to the C library.
  char token[64];
  const size_t length = static_cast<size_t>(q - start);
  if (length >= sizeof token) return false;
  std::memcpy(token, start, length);
  token[length] = '\0';
  char* parsed_end = nullptr;
  *out = StrictJsonNumber();
  errno = 0;
  if (integer && !negative) {
    const unsigned long long x = std::strtoull(token, &parsed_end, 10);
    if (errno == 0 && parsed_end == token + length) {
      out->value = static_cast<double>(static_cast<uint64_t>(x));
      out->integer = true;
      out->fits_int64 = x <= static_cast<unsigned long long>(std::numeric_limits<int64_t>::max());
      out->as_int64 = out->fits_int64 ? static_cast<int64_t>(x) : 0;
      p_ = q;
      return true;
    }
  } else if (integer) {
    const long long x = std::strtoll(token, &parsed_end, 10);
    if (errno == 0 && parsed_end == token + length) {
      out->value = static_cast<double>(static_cast<int64_t>(x));
      out->integer = true;
      out->fits_int64 = true;
      out->as_int64 = static_cast<int64_t>(x);
      p_ = q;
      return true;
    }
  }
  // A fraction, an exponent, or an integer out of range: nlohmann's float.
  errno = 0;
  const double value = std::strtod(token, &parsed_end);
  if (parsed_end != token + length) return false;
  *out = StrictJsonNumber();
  out->value = value;
  p_ = q;
  return true;
}

bool StrictJsonReader::AtEnd() {
  SkipSpace();
  return p_ == end_;
}

}  // namespace motive
