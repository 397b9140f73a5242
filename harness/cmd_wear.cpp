// gearval wear CASE --out DIR
//
// Runs the Archard wear evolution of the seed's Fig. 7 for the case and writes, for every
// N in wear.output_cycles (pinion revolutions):
//   wear_profile.csv      cycles, gear, roll angle / roll distance / radius, depth_m
//   tvms_analytic.csv     the worn TVMS over one mesh period (as `gearval tvms`) + cycles, LSFs
//   wear_coefficient.csv  contact conditions and k_w along the path of contact
//   wear_summary.csv      max pinion-root wear, mean stiffness and its reduction
//   wear_convergence.csv  the Delta-N halving check (when wear.convergence_check)
// Exit 1 when the halving check exceeds wear.convergence_tolerance (outputs are still written).
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "analytic/wear_evolution.h"
#include "case_model/case_file.h"
#include "harness/commands.h"
#include "case_model/wear_case.h"
#include "util/atomic_file.h"
#include "util/csv.h"
#include "util/error.h"

namespace gearval::cli {

namespace fs = std::filesystem;
using namespace analytic;

namespace {

std::string profile_csv(const GearPair& pair, const std::vector<WearSnapshot>& snaps) {
  CsvTable t({"cycles", "gear", "roll_angle_rad", "roll_distance_m", "radius_m", "depth_m"});
  for (const auto& s : snaps) {
    for (int g = 0; g < 2; ++g) {
      const WearProfile& p = g == 0 ? s.state.pinion : s.state.wheel;
      const double rb = g == 0 ? pair.pinion().base_radius : pair.wheel().base_radius;
      // Wheel teeth have seen N z1/z2 cycles; the cycles column is the pinion count N for both.
      for (std::size_t i = 0; i < p.roll().size(); ++i) {
        const double xi = p.roll()[i];
        t.row().add(s.state.cycles).add(std::string(g == 0 ? "pinion" : "wheel")).add(xi)
            .add(rb * xi).add(rb * std::sqrt(1 + xi * xi)).add(p.depths()[i]);
      }
    }
  }
  return t.str();
}

std::string tvms_csv(const std::vector<WearSnapshot>& snaps, const WearEvolution& ev, int points) {
  CsvTable t({"cycles", "theta_rad", "zone", "k_N_per_m", "k_pair1_N_per_m", "k_pair2_N_per_m",
              "y_pair1_m", "y_pair2_m", "alpha1_pinion_pair1_rad", "alpha1_wheel_pair1_rad",
              "lsf_pair1", "lsf_pair2", "gap_m", "contact_state", "delta_pair1_m",
              "delta_pair2_m"});
  for (const auto& s : snaps) {
    const WornMesh mesh(ev.gear_pair(), ev.stiffness_options(), s.state, ev.meshing_force());
    for (const auto& p : mesh.period(points)) {
      const MeshPoint& m = p.mesh;
      t.row().add(s.state.cycles).add(m.theta).add(std::string(zone_name(m.zone))).add(m.stiffness)
          .add(m.pair1.stiffness).add(m.pair2.stiffness).add(m.pair1.contact.y)
          .add(m.pair2.contact.in_contact ? m.pair2.contact.y : 0.0)
          .add(m.pair1.contact.alpha1_pinion).add(m.pair1.contact.alpha1_wheel)
          .add(p.share.lsf1).add(p.share.lsf2).add(p.gap)
          .add(std::string(to_string(p.share.state))).add(p.share.delta1).add(p.share.delta2);
    }
  }
  return t.str();
}

std::string coefficient_csv(const std::vector<WearSnapshot>& snaps) {
  CsvTable t({"cycles", "t_rad", "y_m", "zone", "lsf", "load_N", "roll_pinion_rad",
              "roll_wheel_rad", "reduced_radius_m", "half_width_m", "p_max_Pa", "pressure_Pa",
              "speed_pinion_m_per_s", "speed_wheel_m_per_s", "sliding_pinion_m", "sliding_wheel_m",
              "film_thickness_m", "lambda", "regime", "k_w0_per_Pa", "k_w_per_Pa",
              "wear_per_cycle_pinion_m", "wear_per_cycle_wheel_m"});
  for (const auto& s : snaps)
    for (const auto& p : s.path) {
      const ContactWear& w = p.wear;
      t.row().add(s.state.cycles).add(p.tooth.t).add(p.tooth.contact.y)
          .add(std::string(zone_name(p.tooth.zone))).add(p.tooth.lsf).add(p.load)
          .add(p.tooth.contact.roll_pinion).add(p.tooth.contact.roll_wheel).add(w.reduced_radius)
          .add(w.half_width).add(w.p_max).add(w.pressure).add(p.input.speed_pinion)
          .add(p.input.speed_wheel).add(w.sliding_pinion).add(w.sliding_wheel)
          .add(w.film_thickness).add(w.lambda).add(std::string(to_string(w.regime))).add(w.k_w0)
          .add(w.k_w).add(w.wear_pinion).add(w.wear_wheel);
    }
  return t.str();
}

}  // namespace

void add_wear_commands(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "wear", "Archard wear evolution (Fig. 7): worn profiles, worn TVMS with load sharing");
  static std::string case_file, out_dir;
  static int points = 0;
  static bool no_check = false;
  cmd->add_option("CASE", case_file, "case file (TOML)")->required();
  cmd->add_option("--out", out_dir, "output directory")->required();
  cmd->add_option("--points", points, "TVMS positions per mesh period (overrides tvms.points_per_period)")
      ->check(CLI::Range(8, 10000000));
  cmd->add_flag("--no-convergence-check", no_check, "skip the Delta-N halving check");
  cmd->callback([] {
    const Case c = load_case(case_file);
    const GearPair pair = make_gear_pair(c);
    const int n = points > 0 ? points : c.tvms.points_per_period;
    const WearEvolution ev(pair, c.stiffness, operating_point(c), lubricant(c), c.wear);
    const auto& a = c.wear.archard;
    std::cout << fmt::format(
        "wear {}: F = {:.2f} N, k_w {} (L_w {}, S_w {}, E_m {}, E_e {}, x{:g}), pressure {}, film {}, "
        "eta0 {:g} Pa s; Delta N {}; {} grid nodes\n",
        c.name, ev.meshing_force(), to_string(a.coefficient_model), to_string(a.load_group),
        to_string(a.roughness_group), to_string(a.group_modulus), to_string(a.equivalent_modulus),
        a.coefficient_scale, to_string(a.pressure), to_string(a.film),
        c.lubrication.dynamic_viscosity,
        c.wear.step_control == StepControl::adaptive
            ? fmt::format("adaptive (<= {:g} um per update, <= {:g} cycles)", c.wear.max_increment * 1e6,
                          c.wear.max_delta_cycles)
            : fmt::format("fixed {:g} cycles", c.wear.delta_cycles),
        ev.grid().size());
    const auto snaps = ev.run();

    const fs::path out(out_dir);
    write_file_atomic(out / "wear_profile.csv", profile_csv(pair, snaps));
    write_file_atomic(out / "tvms_analytic.csv", tvms_csv(snaps, ev, n));
    write_file_atomic(out / "wear_coefficient.csv", coefficient_csv(snaps));

    const std::size_t nodes = ev.grid().size();
    const WearSummary base = ev.summarize(ev.make_state(0, std::vector<double>(nodes, 0.0),
                                                        std::vector<double>(nodes, 0.0)), n);
    CsvTable t({"cycles", "updates", "max_wear_pinion_root_m", "max_wear_pinion_m",
                "max_wear_wheel_m", "mean_stiffness_N_per_m", "mean_stiffness_reduction_N_per_m",
                "mean_stiffness_reduction_percent", "mean_stiffness_dtp_N_per_m",
                "dtp_reduction_percent", "mean_stiffness_stp_N_per_m", "stp_reduction_percent"});
    for (const auto& s : snaps) {
      const WearSummary w = ev.summarize(s.state, n);
      const double dk = base.mean_stiffness - w.mean_stiffness;
      const double pct = 100 * dk / base.mean_stiffness;
      const double pd = 100 * (base.mean_stiffness_dtp - w.mean_stiffness_dtp) / base.mean_stiffness_dtp;
      const double ps = 100 * (base.mean_stiffness_stp - w.mean_stiffness_stp) / base.mean_stiffness_stp;
      t.row().add(s.state.cycles).add(s.steps).add(w.max_pinion_root).add(w.max_pinion)
          .add(w.max_wheel).add(w.mean_stiffness).add(dk).add(pct).add(w.mean_stiffness_dtp).add(pd)
          .add(w.mean_stiffness_stp).add(ps);
      std::cout << fmt::format(
          "  N = {:>9g}: max pinion-root wear {:8.3f} um, wheel {:7.3f} um; mean K {:.5e} N/m, "
          "reduction {:.4e} N/m ({:.3f} %; DTP {:.3f} %, STP {:.3f} %)\n",
          s.state.cycles, w.max_pinion_root * 1e6, w.max_wheel * 1e6, w.mean_stiffness, dk, pct,
          pd, ps);
    }
    write_file_atomic(out / "wear_summary.csv", t.str());

    if (c.wear.convergence_check && !no_check) {
      const ConvergenceReport r = ev.check_convergence(snaps, n);
      CsvTable ct({"tolerance", "max_wear_change", "stiffness_reduction_change", "updates",
                   "updates_half_step", "passed"});
      ct.row().add(r.tolerance).add(r.max_wear_change).add(r.stiffness_change).add(r.steps)
          .add(r.steps_half).add(std::string(r.passed() ? "true" : "false"));
      write_file_atomic(out / "wear_convergence.csv", ct.str());
      std::cout << fmt::format(
          "Delta-N halving: max pinion-root wear changes {:.2e}, mean stiffness reduction {:.2e} "
          "(tolerance {:g}; {} -> {} updates)\n",
          r.max_wear_change, r.stiffness_change, r.tolerance, r.steps, r.steps_half);
      if (!r.passed()) {
        std::cout << "Wear evolution NOT converged in Delta N: reduce wear.max_increment_um or "
                     "wear.delta_cycles.\n";
        throw CommandExit{static_cast<int>(ExitCode::out_of_tolerance)};
      }
    }
    std::cout << fmt::format("Wear OK: {} outputs -> {}\n", snaps.size(), out.string());
  });
}

}  // namespace gearval::cli
