// Lengths in the plane for the contact searches' inner loops.
#pragma once
#include <cmath>

namespace gearval {

// sqrt(dx^2 + dy^2): std::hypot guards against overflow and underflow, which coordinates of a
// gear in metres never reach, at several times the cost (a fifth of a contact solve's time).
inline double planar_length(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }

}  // namespace gearval
