#include "analytic/mesh_stiffness.h"
#include "util/numbers.h"

#include <cmath>

namespace gearval::analytic {

namespace {
}

double hertz_stiffness(double youngs_modulus, double poisson_ratio, double face_width) {
  return pi * youngs_modulus * face_width / (4.0 * (1.0 - poisson_ratio * poisson_ratio));
}

MeshStiffness::MeshStiffness(const GearPair& pair, const StiffnessOptions& options,
                             const FlankWear* pinion_wear, const FlankWear* wheel_wear)
    : pair_(pair),
      pinion_(pair.pinion(), pair.parameters().youngs_modulus, pair.parameters().poisson_ratio,
              pair.parameters().face_width, options, pinion_wear),
      wheel_(pair.wheel(), pair.parameters().youngs_modulus, pair.parameters().poisson_ratio,
             pair.parameters().face_width, options, wheel_wear),
      hertz_compliance_(1.0 / hertz_stiffness(pair.parameters().youngs_modulus,
                                              pair.parameters().poisson_ratio,
                                              pair.parameters().face_width)) {}

PairStiffness MeshStiffness::pair(double theta, int j) const {
  PairStiffness p;
  p.contact = pair_.pair_contact(theta, j);
  if (!p.contact.in_contact) return p;
  p.pinion = pinion_.compliance(p.contact.alpha1_pinion);
  p.wheel = wheel_.compliance(p.contact.alpha1_wheel);
  p.hertz_compliance = hertz_compliance_;
  p.stiffness = 1.0 / (hertz_compliance_ + p.pinion.total() + p.wheel.total());  // Eq. 3.34
  return p;
}

MeshPoint MeshStiffness::at(double theta) const {
  MeshPoint m;
  m.theta = pair_.reduce(theta);
  m.zone = pair_.zone(m.theta);
  m.pair1 = pair(m.theta, 0);
  m.pair2 = pair(m.theta, 1);
  m.stiffness = m.pair1.stiffness + m.pair2.stiffness;
  return m;
}

std::vector<MeshPoint> MeshStiffness::period(int points) const {
  std::vector<MeshPoint> out;
  out.reserve(points);
  for (int i = 0; i < points; ++i) out.push_back(at(i * pair_.mesh_period() / points));
  return out;
}

}  // namespace gearval::analytic
