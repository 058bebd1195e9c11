// The strict JSON reader's numbers (exporters/strict_json.h) are the doubles
// nlohmann::json makes of the same tokens, bit for bit: its own exact path
// (Clinger's) where the digits allow it, strtod elsewhere.
#include "exporters/strict_json.h"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

namespace motive {
namespace {

/// The token through the strict reader and through nlohmann (as an array element, as in scene_gt.json).
void ExpectSameDouble(const std::string& token) {
  const std::string text = "[" + token + "]";
  StrictJsonReader in(text);
  StrictJsonNumber number;
  ASSERT_TRUE(in.Consume('[')) << token;
  ASSERT_TRUE(in.Number(&number)) << token;
  const double expected = nlohmann::json::parse(text)[0].get<double>();
  EXPECT_EQ(std::memcmp(&number.value, &expected, sizeof(double)), 0)
      << token << ": " << number.value << " against " << expected;
  EXPECT_EQ(number.integer, nlohmann::json::parse(text)[0].is_number_integer()) << token;
}

TEST(StrictJsonTest, NumbersAreNlohmannsDoublesBitForBit) {
  for (const char* token : {"0", "-0", "0.0", "-0.0", "0e0", "-0E-5", "1", "-1", "0.1", "0.3", "123456789012345",
                            "1234567890123456", "0.000000000000000000000123", "1e22", "1e23", "9007199254740993",
                            "9007199254740993.0", "2.2250738585072014e-308", "4.9e-324", "1.7976931348623157e308",
                            "18446744073709551615", "18446744073709551616", "-9223372036854775808",
                            "-9223372036854775809", "0.997541", "-0.750714", "1642.606", "12.5e-1", "1E+2"})
    ExpectSameDouble(token);
  // Random tokens of every length, point and exponent around the fast path's edges.
  std::mt19937 rng(20);
  for (int i = 0; i < 200000; ++i) {
    std::string token = rng() % 2 ? "-" : "";
    const int digits = 1 + static_cast<int>(rng() % 19);
    const int point = static_cast<int>(rng() % (digits + 1));
    std::string mantissa;
    for (int d = 0; d < digits; ++d) mantissa += static_cast<char>('0' + rng() % 10);
    while (mantissa.size() > 1 && mantissa[0] == '0' && (point == 0 || point > 1)) mantissa.erase(0, 1);
    const int at = std::min(point, static_cast<int>(mantissa.size()));
    if (at == 0) token += "0." + mantissa;
    else if (at < static_cast<int>(mantissa.size())) token += mantissa.substr(0, at) + "." + mantissa.substr(at);
    else token += mantissa;
    if (token.find('.') == std::string::npos && mantissa.size() > 1 && mantissa[0] == '0') continue;
    if (rng() % 2) token += "e" + std::to_string(static_cast<int>(rng() % 61) - 30);
    ExpectSameDouble(token);
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(StrictJsonTest, WhatItDoesNotTakeIsLeftToTheDocumentReader) {
  for (const char* text : {"[01]", "[1.]", "[.5]", "[1e]", "[+1]", "[1x]", "[NaN]", "[true]", "[\"a\\n\"]",
                           "[\"caf\xC3\xA9\"]"}) {
    StrictJsonReader in(text);
    StrictJsonNumber number;
    std::string_view string;
    ASSERT_TRUE(in.Consume('['));
    EXPECT_FALSE(in.Number(&number)) << text;
    EXPECT_FALSE(in.String(&string)) << text;
  }
}

}  // namespace
}  // namespace motive
