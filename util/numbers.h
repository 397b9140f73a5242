// Mathematical constants (g++ 12 has <numbers>, but one name across the code base reads better).
#pragma once

namespace gearval {

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double degree = pi / 180;  // [rad]

}  // namespace gearval
