// Contact set-up of the gear-pair solve (fem/gear_stiffness.h): which edges carry contact and
// which gear is the slave. No ccx needed: meshes at level 0 only.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "analytic/gear_geometry.h"
#include "fem/ccx_deck.h"
#include "fem/gear_stiffness.h"
#include "case_model/case_file.h"
#include "meshing/gear_pair_mesh.h"
#include "util/atomic_file.h"
#include "util/csv.h"
#include "util/error.h"

using namespace gearval;
using namespace gearval::fem;

namespace {
meshing::GearPairModel table1_mesh(double theta) {
  meshing::MeshRequest r;
  r.theta = theta;
  r.settings.level = 0;
  return meshing::build_gear_pair_mesh(analytic::GearPairParameters{}, r, "test");
}
}  // namespace

TEST_CASE("Contact extent: tooth joins drive-side fillet, involute and tip land, involute is the flank",
          "[fem][contact]") {
  auto model = table1_mesh(0.05);
  auto& m = model.mesh;
  for (const char* gear : {"pinion", "wheel"})
    for (int j = -1; j <= 1; ++j) {
      const std::string flank = fmt::format("{}_flank_{}", gear, j);
      INFO(flank);
      CHECK(contact_surface(m, ContactExtent::involute, gear, j, flank) == flank);
      const std::string joined = contact_surface(m, ContactExtent::tooth, gear, j, flank);
      CHECK(joined == fmt::format("{}_contact_{}", gear, j));
      const auto& root = m.surfaces.at(fmt::format("{}_root_{}", gear, j));
      const auto& tip = m.surfaces.at(fmt::format("{}_tip_{}", gear, j));
      REQUIRE(!root.empty());
      REQUIRE(!tip.empty());
      const auto& all = m.surfaces.at(joined);
      CHECK(all.size() == root.size() + m.surfaces.at(flank).size() + tip.size());
      // No edge twice, and all edges of one gear.
      std::set<std::pair<int, int>> seen;
      const int body = std::string(gear) == "pinion" ? 0 : 1;
      for (const auto& f : all) {
        CHECK(seen.insert({f.element, f.face}).second);
        CHECK(m.elements.at(f.element - 1).body == body);
      }
      // The tip land lies on the tip circle, its edge rounds (tip_edge_radius deep) just inside.
      const analytic::GearPair pair({});  // g refers into it: a temporary would dangle
      const auto& g = std::string(gear) == "pinion" ? pair.pinion() : pair.wheel();
      const auto& centre = body == 0 ? model.pinion_centre : model.wheel_centre;
      const double round = meshing::MeshSettings{}.tip_edge_radius;
      REQUIRE(round > 0);
      int on_circle = 0;
      for (const auto& f : tip) {
        const auto& e = m.elements.at(f.element - 1);
        const auto en = edge_nodes(e.type, f.face);
        const auto& a = m.nodes.at(e.nodes[en.a] - 1);
        const double r = std::hypot(a.x - centre[0], a.y - centre[1]);
        CHECK(r <= g.tip_radius * (1 + 1e-9));
        CHECK(r >= g.tip_radius - round * (1 + 1e-6));
        on_circle += std::abs(r - g.tip_radius) < 1e-9 * g.tip_radius;
      }
      CHECK(on_circle >= 2);
    }
  // Building it twice replaces, not appends.
  const std::size_t n = m.surfaces.at("pinion_contact_0").size();
  contact_surface(m, ContactExtent::tooth, "pinion", 0, "pinion_flank_0");
  CHECK(m.surfaces.at("pinion_contact_0").size() == n);
  m.surfaces.erase("wheel_tip_1");
  CHECK_THROWS_AS(contact_surface(m, ContactExtent::tooth, "wheel", 1, "wheel_flank_1"), InputError);
}

TEST_CASE("tip_side slave: the gear whose tip is nearer the contact point", "[fem][contact]") {
  const analytic::GearPair pair({});
  // theta = 0: pair 0 enters at the wheel tip, pair 1 leaves at the pinion tip, pair -1 is
  // still before the wheel-tip end of the path.
  CHECK(tip_nearer_wheel(pair, pair.pair_contact(0.0, 0)));
  CHECK(!tip_nearer_wheel(pair, pair.pair_contact(0.0, 1)));
  CHECK(tip_nearer_wheel(pair, pair.pair_contact(0.0, -1)));
  // Along pair 0's path the choice flips once, where the distances to both tips are equal.
  const double rb1 = pair.pinion().base_radius, rb2 = pair.wheel().base_radius;
  int flips = 0;
  bool last = true;
  for (int i = 0; i <= 200; ++i) {
    const double theta = i * pair.contact_ratio() * pair.mesh_period() / 200;
    const auto k = pair.pair_contact(theta, 0);
    const bool w = tip_nearer_wheel(pair, k);
    if (w != last) {
      ++flips;
      CHECK(rb1 * (pair.pinion().tip_roll - k.roll_pinion) ==
            Approx(rb2 * (pair.wheel().tip_roll - k.roll_wheel)).margin(0.02 * pair.line_of_action_length()));
    }
    last = w;
  }
  CHECK(flips == 1);
  CHECK(!last);  // ends at the pinion tip
}

TEST_CASE("the line-of-action reaction check applies only while every loaded contact is on the involutes",
          "[fem][contact]") {
  const double F = 1e4;
  auto pair = [](bool in_theory, bool on_flanks, double force) {
    PairResult p;
    p.in_contact_theory = in_theory;
    p.on_flanks = on_flanks;
    p.force = force;
    return p;
  };
  CHECK_FALSE(loaded_contact_off_involutes({pair(true, true, 6e3), pair(true, true, 4e3)}, F));
  // Load-extended contact: a pair outside its kinematic contact (its tip corner) carries load.
  CHECK(loaded_contact_off_involutes({pair(true, true, 8e3), pair(false, false, 2e3)}, F));
  // The leaving pair's kinematic contact falls on the tip edge round.
  CHECK(loaded_contact_off_involutes({pair(true, false, 3e3), pair(true, true, 7e3)}, F));
  // Below 1 % of F a pair does not count as loaded.
  CHECK_FALSE(loaded_contact_off_involutes({pair(true, true, 1e4), pair(false, false, 0.5 * 0.01 * F)}, F));
}

TEST_CASE("a sweep starts the positions beside the zone switches first", "[fem]") {
  const analytic::GearPair pair(analytic::GearPairParameters{});
  const double P = pair.mesh_period(), td = pair.dtp_duration();
  // Mid-DTP, on the STP->DTP switch, mid-STP, next period's theta_d + 0.01 (reduces to 0.01
  // from the switch), 0.03 before the period's end.
  const std::vector<double> thetas = {0.5 * td, 0.0, 0.5 * (td + P), P + td + 0.01, P - 0.03};
  const std::vector<std::size_t> order = hardest_first(pair, thetas);
  CHECK(order == std::vector<std::size_t>{1, 3, 4, 2, 0});  // distances 0, 0.01, 0.03, 0.088, 0.108
}

TEST_CASE("the study's switch and near-switch sentinels are the sweep's own positions", "[fem]") {
  // A sentinel beside a sweep position would measure a contact state the sweep never solves, and
  // one at the wrong sweep position another state than its name says (dtp_before_exit solved at
  // the grid point 0.000125 rad before theta_d is not the state 0.02 P before it).
  const analytic::GearPair pair(analytic::GearPairParameters{});
  const double P = pair.mesh_period(), td = pair.dtp_duration();
  const auto sweep = period_positions(pair, 24);
  const auto sentinels = study_sentinels(pair);
  REQUIRE(sentinels.size() == 8);
  std::set<std::string> names;
  int on_sweep = 0;
  for (const auto& [name, theta] : sentinels) {
    INFO(name << " at " << theta);
    names.insert(name);
    CHECK(theta >= 0);
    CHECK(theta < P);
    if (name.find("middle") != std::string::npos) {
      CHECK(std::abs(pair.reduce(theta) - (name == "dtp_middle" ? 0.5 * td : 0.5 * (td + P))) < 1e-15);
      continue;
    }
    if (name == "switch_dtp_to_stp") {  // theta_d itself: the sweep brackets it at theta_d -/+ 0.02 P
      CHECK(theta == td);
      continue;
    }
    CHECK(std::find(sweep.begin(), sweep.end(), theta) != sweep.end());  // the same double
    ++on_sweep;
  }
  CHECK(names.size() == 8);
  CHECK(on_sweep == 5);  // theta = 0 and the four at 0.02 P beside the switches
  // Zones: the DTP-side near-switch sentinels are DTP in theory, the load-extended ones STP.
  const auto theta_of = [&](const char* n) {
    return std::find_if(sentinels.begin(), sentinels.end(), [&](const auto& s) { return s.first == n; })->second;
  };
  CHECK(pair.zone(theta_of("dtp_after_entry")) == analytic::MeshZone::dtp);
  CHECK(pair.zone(theta_of("dtp_before_exit")) == analytic::MeshZone::dtp);
  CHECK(pair.zone(theta_of("extended_dtp_after_switch")) == analytic::MeshZone::stp);
  CHECK(pair.zone(theta_of("extended_dtp_before_switch")) == analytic::MeshZone::stp);
  // Each near-switch sentinel 0.02 P from its switch, on the side its name says.
  const double eps = switch_offset_fraction * P;
  CHECK(std::abs(theta_of("dtp_after_entry") - eps) < 1e-15);
  CHECK(std::abs(td - theta_of("dtp_before_exit") - eps) < 1e-15);
  CHECK(std::abs(theta_of("extended_dtp_after_switch") - td - eps) < 1e-15);
  CHECK(std::abs(P - theta_of("extended_dtp_before_switch") - eps) < 1e-15);
}

TEST_CASE("a small first load increment only at the load-extended positions", "[fem]") {
  FemProblem c;
  c.fem.first_increment = 0.5;
  c.fem.first_increment_extended = 0.05;
  const analytic::GearPair pair(c.gear);
  const double P = pair.mesh_period(), td = pair.dtp_duration();
  // The four positions of a 24-point period that the FE finds loaded as DTP while the kinematics
  // says STP (fem/README.md): theta_d + 0.02 P, theta_d + 0.05 P, P - 0.05 P, P - 0.02 P.
  for (double th : {td + 0.02 * P, td + 0.05 * P, P - 0.05 * P, P - 0.02 * P, 2 * P - 0.02 * P})
    CHECK(first_increment(c, pair, th) == 0.05);
  // Inside the DTP (even right at the switches), mid-STP, and just beyond the window.
  for (double th : {0.0, 0.02 * P, td - 0.02 * P, td, 0.5 * (td + P), td + 0.1 * P, P - 0.1 * P})
    CHECK(first_increment(c, pair, th) == 0.5);
}

TEST_CASE("load control: auto is torque for node-to-surface, rotation for surface-to-surface", "[fem]") {
  FemProblem c;  // the defaults: quad4, surface-to-surface contact
  CHECK(contact_formulation(c) == ContactFormulation::surface_to_surface);
  CHECK(load_control(c) == LoadControl::rotation);
  c.fem.contact_auto = true;  // fem.contact = "auto": quad4 -> node-to-surface
  CHECK(contact_formulation(c) == ContactFormulation::node_to_surface);
  CHECK(load_control(c) == LoadControl::torque);
  c.mesh.element = meshing::ElementType::quad8;  // auto -> surface-to-surface
  CHECK(load_control(c) == LoadControl::rotation);
  c.mesh.element = meshing::ElementType::quad4;
  c.fem.contact_auto = false;
  CHECK(load_control(c) == LoadControl::rotation);
  c.fem.load_control = LoadControl::rotation;
  CHECK(load_control(c) == LoadControl::rotation);
  // Torque with surface-to-surface contact is singular in ccx (measured): refused up front, with
  // the case file and the key in the message.
  c.fem.load_control = LoadControl::torque;
  c.origin = "cases/x.toml";
  try {
    load_control(c);
    FAIL("torque + surface_to_surface accepted");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK(m.find("cases/x.toml") != std::string::npos);
    CHECK(m.find("fem.load_control") != std::string::npos);
    CHECK(m.find("\"rotation\"") != std::string::npos);
  }
  c.fem.contact = ContactFormulation::node_to_surface;
  CHECK(load_control(c) == LoadControl::torque);
  c.fem.load_control = LoadControl::rotation;  // allowed: the consistency test solves N2S both ways
  CHECK(load_control(c) == LoadControl::rotation);
  // Rotation control's bracketing steps are 1 + s (-4 ... 2) times the guess: s above 0.2 is refused.
  c.fem.tangent_step = 0.2;
  CHECK(load_control(c) == LoadControl::rotation);
  c.fem.tangent_step = 0.25;
  CHECK_THROWS_AS(load_control(c), InputError);
  c.fem.load_control = LoadControl::torque;
  CHECK(load_control(c) == LoadControl::torque);  // torque control takes any tangent step
}

TEST_CASE("rotation control: the rotation at a torque comes from the two samples that bracket it", "[fem]") {
  const std::vector<double> T = {100, 200, 300, 400}, th = {1.0, 1.9, 2.7, 3.4};
  CHECK(interpolate_rotation(T, th, 100) == Approx(1.0));
  CHECK(interpolate_rotation(T, th, 250) == Approx(2.3));
  CHECK(interpolate_rotation(T, th, 302) == Approx(2.714));
  CHECK(interpolate_rotation(T, th, 400) == Approx(3.4));
  CHECK_THROWS_AS(interpolate_rotation(T, th, 99.9), std::invalid_argument);
  CHECK_THROWS_AS(interpolate_rotation(T, th, 400.1), std::invalid_argument);
  CHECK_THROWS_AS(interpolate_rotation({100}, {1.0}, 100), std::invalid_argument);
  // A falling segment (a step that ended on a wrong contact state) is skipped, not used.
  const std::vector<double> T2 = {100, 300, 250, 400}, th2 = {1.0, 2.0, 3.0, 4.0};
  CHECK(interpolate_rotation(T2, th2, 275) == Approx(1.875));
  CHECK(interpolate_rotation(T2, th2, 350) == Approx(3.0 + 100.0 / 150.0));
}

TEST_CASE("a campaign budgets each body and position job the peak memory its level took in the shipped runs",
          "[fem]") {
  // The budgets behind expected_body_memory_mb / expected_position_memory_mb follow chen2021's
  // shipped campaign (bodies_timing.csv: both gears' ccx runs and the building process, which
  // overlap; convergence_timing.csv: the study's solves): at least the measured peak, bodies at
  // most 15 % above it. A run that needs more fails this until the table follows.
  const std::string dir = std::string(GEARVAL_SOURCE_DIR) + "/reports/results/chen2021/";
  const auto bodies = gearval::parse_csv(gearval::read_file(dir + "bodies_timing.csv"), "bodies_timing.csv");
  std::map<int, double> body_peak;
  for (std::size_t i = 0; i < bodies.rows.size(); ++i) {
    const int level = static_cast<int>(bodies.number(i, "level"));
    // Two rows per level (pinion, wheel): their ccx peaks, and the builder's own peak once.
    body_peak[level] += bodies.number(i, "max_rss_MB") + 0.5 * bodies.number(i, "gearval_max_rss_MB");
  }
  REQUIRE(body_peak.size() >= 3);
  for (const auto& [level, mb] : body_peak) {
    INFO("level " << level << ": shipped body peak " << mb << " MB");
    CHECK(gearval::fem::expected_body_memory_mb(level) >= mb);
    CHECK(gearval::fem::expected_body_memory_mb(level) <= 1.15 * mb);
  }
  // The study job solves every level's sentinels in one process, budgeted at its finest level.
  const auto study = gearval::parse_csv(gearval::read_file(dir + "convergence_timing.csv"), "convergence_timing.csv");
  double study_peak = 0;
  int finest = 0;
  for (std::size_t i = 0; i < study.rows.size(); ++i) {
    study_peak = std::max(study_peak, study.number(i, "max_rss_MB"));
    finest = std::max(finest, static_cast<int>(study.number(i, "level")));
  }
  REQUIRE(study_peak > 0);
  INFO("study peak " << study_peak << " MB, finest level " << finest);
  CHECK(gearval::fem::expected_position_memory_mb(finest) >= study_peak);
}
