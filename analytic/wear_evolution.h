// Wear evolution loop of the seed's Fig. 7: wear increments frozen over Delta N cycles
// (Flodin & Andersson 1997), profile update, then TVMS and load sharing recomputed with the worn
// profiles. Identical teeth, single-sided wear (driving pinion flank, driven wheel flank).
// Cycle counts are pinion revolutions N; a wheel tooth has then seen N z1/z2 mesh cycles.
#pragma once
#include <vector>

#include "analytic/archard_wear.h"
#include "analytic/gear_geometry.h"
#include "analytic/stiffness_options.h"
#include "analytic/wear_mesh.h"
#include "analytic/wear_state.h"
#include "util/numbers.h"

namespace gearval::analytic {

enum class StepControl {
  adaptive,  // default: Delta N = max_increment / (largest depth rate on either flank), capped
  fixed,     // Delta N = delta_cycles
};
const char* to_string(StepControl v);

struct WearSettings {
  ArchardOptions archard;
  std::vector<double> output_cycles{0, 2.25e5, 5e5, 1e6};  // pinion revolutions N
  StepControl step_control = StepControl::adaptive;
  double delta_cycles = 1e4;          // fixed Delta N [pinion revolutions]
  double max_increment = 0.1e-6;      // adaptive: largest depth increment per update [m]
  double max_delta_cycles = 1e5;      // adaptive: upper bound on Delta N [pinion revolutions]
  int profile_points_per_period = 60; // wear-grid spacing: mesh period / this, along the path
  bool convergence_check = true;      // rerun with Delta N halved and compare (gearval wear)
  double convergence_tolerance = 0.01;  // relative change allowed by the halving check
};

struct OperatingPoint {
  double torque = 302;                               // pinion torque T [N m]
  double pinion_speed = 100 * 2 * pi / 60;  // omega_1 [rad/s]
};

// Contact conditions of one wear-grid node (one mating point pair) at a given wear state.
struct PathSample {
  ToothLoad tooth;    // position, zone, load sharing factor
  double load = 0;    // F_P = LSF F [N] (Eq. 2.10)
  ContactInput input; // curvature radii and rolling speeds of the two mating points
  ContactWear wear;   // Hertz, sliding, film, coefficient, per-cycle increments (Eq. 2.2)
};

struct WearSnapshot {
  WearState state;
  long long steps = 0;           // profile updates performed to reach this state
  std::vector<PathSample> path;  // conditions along the path of contact at this state
};

// Stiffness figures of one wear state over one mesh period.
struct WearSummary {
  double cycles = 0;
  double max_pinion_root = 0;  // largest pinion depth below the pitch point (dedendum) [m]
  double max_pinion = 0, max_wheel = 0;  // largest depth anywhere on each flank [m]
  double mean_stiffness = 0, mean_stiffness_dtp = 0, mean_stiffness_stp = 0;  // [N/m]
};

struct ConvergenceReport {
  double tolerance = 0;
  double max_wear_change = 0;       // max over outputs of |h(dN) - h(dN/2)| / h(dN/2), pinion root
  double stiffness_change = 0;      // max over outputs of |dK(dN) - dK(dN/2)| / dK(dN/2), mean reduction
  long long steps = 0, steps_half = 0;
  bool passed() const { return max_wear_change <= tolerance && stiffness_change <= tolerance; }
};

class WearEvolution {
 public:
  // Throws InputError on bad settings (negative or unsorted cycles, non-positive steps).
  WearEvolution(const GearPair& pair, const StiffnessOptions& stiffness,
                const OperatingPoint& operation, const Lubricant& lubricant,
                const WearSettings& settings);

  // One snapshot per distinct output cycle count, ascending. step_scale multiplies Delta N
  // (0.5 for the convergence check).
  std::vector<WearSnapshot> run(double step_scale = 1.0) const;
  // Snapshot at one cycle count, stepping through the configured outputs below it so that the
  // result equals the matching snapshot of run() when `cycles` is one of the outputs.
  WearSnapshot state_at(double cycles) const;

  std::vector<PathSample> sample_path(const WearState& state) const;
  WearSummary summarize(const WearState& state, int points_per_period) const;
  ConvergenceReport check_convergence(const std::vector<WearSnapshot>& base,
                                      int points_per_period) const;

  double meshing_force() const { return force_; }  // F = T / r_b1 [N] (Eq. 2.11)
  const std::vector<double>& grid() const { return grid_; }  // node positions t [rad]
  const GearPair& gear_pair() const { return pair_; }
  const ArchardWear& archard() const { return archard_; }
  const WearSettings& settings() const { return settings_; }
  const StiffnessOptions& stiffness_options() const { return stiffness_; }
  WearState make_state(double cycles, const std::vector<double>& pinion_depth,
                       const std::vector<double>& wheel_depth) const;

 private:
  std::vector<WearSnapshot> run_to(const std::vector<double>& outputs, double step_scale) const;
  const GearPair& pair_;
  StiffnessOptions stiffness_;
  OperatingPoint operation_;
  WearSettings settings_;
  ArchardWear archard_;
  double force_ = 0;
  std::vector<double> grid_;         // t of each node: pinion roll = tan(beta1) + t
  std::vector<double> roll_pinion_, roll_wheel_;  // per node (wheel decreasing along the grid)
};

}  // namespace gearval::analytic
