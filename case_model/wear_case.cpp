#include "case_model/wear_case.h"
#include "util/numbers.h"

namespace gearval {

analytic::OperatingPoint operating_point(const Case& c) {
  analytic::OperatingPoint op;
  op.torque = c.operation.torque;
  op.pinion_speed = c.operation.pinion_speed * 2.0 * pi / 60.0;  // rpm -> rad/s
  return op;
}

analytic::Lubricant lubricant(const Case& c) {
  analytic::Lubricant l;
  l.composite_roughness = c.lubrication.composite_roughness;
  l.pressure_viscosity = c.lubrication.pressure_viscosity;
  l.dynamic_viscosity = c.lubrication.dynamic_viscosity;
  return l;
}

analytic::WearState wear_state_at(const Case& c, double cycles) {
  const analytic::GearPair pair = make_gear_pair(c);
  const analytic::WearEvolution evolution(pair, c.stiffness, operating_point(c), lubricant(c), c.wear);
  return evolution.state_at(cycles).state;
}

}  // namespace gearval
