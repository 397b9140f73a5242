// Case -> analytic wear evolution: the entry point for other modules (FE side, campaigns) that
// need the worn profiles of a case at a cycle count.
#pragma once
#include "analytic/wear_evolution.h"
#include "case_model/case_file.h"

namespace gearval {

analytic::OperatingPoint operating_point(const Case& c);  // torque [N m], omega_1 [rad/s]
analytic::Lubricant lubricant(const Case& c);

// Runs the case's [wear] evolution up to `cycles` pinion revolutions (stepping through the
// case's output_cycles below it) and returns the worn state: identical to what `gearval wear`
// writes for that N when `cycles` is one of wear.output_cycles. Throws InputError.
analytic::WearState wear_state_at(const Case& c, double cycles);

}  // namespace gearval
