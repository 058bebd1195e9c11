#include "reasoning/text_format.h"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace motive {

std::string FormatFixed(double value, int digits, const NonFiniteText& non_finite) {
  if (std::isnan(value)) return std::string(non_finite.nan);
  if (std::isinf(value)) return std::string(value > 0 ? non_finite.plus_infinity : non_finite.minus_infinity);
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << value;
  return s.str();
}

}  // namespace motive
