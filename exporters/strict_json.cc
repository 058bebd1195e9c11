#include "exporters/strict_json.h"

#include <cerrno>
#include <cfloat>
#include <cstdint>
#include <clocale>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace motive {

namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }

/// The number [begin, end) (JSON's grammar, checked) as strtod reads it, where that is one IEEE operation on
/// exact operands (Clinger's fast path): at most 15 significant digits m and a decimal exponent k within
/// ±22 make m and 10^|k| exact doubles, and m × 10^k or m / 10^-k, correctly rounded, is the correctly
/// rounded value strtod returns. False (nothing written) otherwise.
bool ExactlyRepresentedDecimal(const char* begin, const char* end, double* value) {
  static constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                            1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
#if FLT_EVAL_METHOD != 0
  return false;  // excess precision (x87) would round twice
#endif
  const char* p = begin;
  const bool negative = *p == '-';
  if (negative) ++p;
  uint64_t mantissa = 0;
  int digits = 0;       // significant digits taken into the mantissa (leading zeros are not)
  int exponent = 0;     // of ten, for the digits after the point
  bool fraction = false;
  for (; p < end && (IsDigit(*p) || *p == '.'); ++p) {
    if (*p == '.') {
      fraction = true;
      continue;
    }
    if (mantissa == 0 && *p == '0') {
      if (fraction) --exponent;
      continue;
    }
    if (++digits > 15) return false;
    mantissa = 10 * mantissa + static_cast<uint64_t>(*p - '0');
    if (fraction) --exponent;
  }
  if (p < end) {  // e or E, then an optional sign and digits
    ++p;
    const bool negative_exponent = *p == '-';
    if (*p == '+' || *p == '-') ++p;
    int given = 0;
    for (; p < end; ++p) {
      if (given > 1000) return false;
      given = 10 * given + (*p - '0');
    }
    exponent += negative_exponent ? -given : given;
  }
  double result;
  if (mantissa == 0) {
    result = 0.0;
  } else if (exponent >= 0 && exponent <= 22) {
    result = static_cast<double>(mantissa) * kPowersOfTen[exponent];
  } else if (exponent < 0 && exponent >= -22) {
    result = static_cast<double>(mantissa) / kPowersOfTen[-exponent];
  } else {
    return false;
  }
  *value = negative ? -result : result;
  return true;
}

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
  // A fraction, an exponent, or an integer out of range: nlohmann's float, strtod's correctly rounded double.
  if (ExactlyRepresentedDecimal(start, q, &out->value)) {
    p_ = q;
    return true;
  }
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
