// Numbers as the CLI and the text exports print them: the one home of the
// fixed-point formatting every table, explanation and summary uses.
#pragma once

#include <string>
#include <string_view>

namespace motive {

/// How a number that is not finite is written.
struct NonFiniteText {
  std::string_view nan = "-";
  std::string_view plus_infinity = "∞";
  std::string_view minus_infinity = "−∞";
};

/// `value` with `digits` decimals ("0.250"), or the text for NaN and ±∞.
std::string FormatFixed(double value, int digits, const NonFiniteText& non_finite = {});

}  // namespace motive
