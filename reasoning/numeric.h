// Numeric constants shared across modules (one definition each).
#pragma once

namespace motive {

/// π, to double precision (the same value as POSIX M_PI).
inline constexpr double kPi = 3.14159265358979323846;

}  // namespace motive
