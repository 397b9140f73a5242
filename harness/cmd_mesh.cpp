// gearval mesh CASE --theta RAD [--cycles N | --wear-file CSV | --synthetic-wear-um D] --out DIR
//
// Meshes the gear pair at one pinion rotation and writes DIR/mesh.msh (Gmsh GUI), DIR/mesh.png
// (whole pair + contact zone), DIR/mesh_*.csv (nodes, elements, surfaces, contact points) and
// DIR/mesh_summary.csv; prints element counts, quality and the drive-flank gaps.
// Examples:
//   gearval mesh cases/chen2021.toml --theta 0.05 --out out/mesh_dtp
//   gearval mesh cases/chen2021.toml --theta 0.30 --synthetic-wear-um 20 --out out/mesh_stp_worn
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <set>

#include "case_model/case_file.h"
#include "harness/commands.h"
#include "case_model/wear_case.h"
#include "meshing/gear_pair_mesh.h"
#include "meshing/mesh_io.h"
#include "meshing/synthetic_wear.h"
#include "util/atomic_file.h"
#include "util/csv.h"
#include "util/error.h"

namespace gearval::cli {

namespace fs = std::filesystem;

namespace {

const char* element_name(meshing::ElementType t) {
  switch (t) {
    case meshing::ElementType::tri3: return "tri3";
    case meshing::ElementType::quad4: return "quad4";
    case meshing::ElementType::tri6: return "tri6";
    case meshing::ElementType::quad8: return "quad8";
  }
  return "?";
}

// Wear CSV: columns cycles, gear (pinion|wheel), roll, depth_m; rows of one cycle count form
// the state (rolls increasing per gear).
analytic::WearState read_wear_file(const fs::path& file, const double* cycles) {
  const CsvData d = parse_csv(read_file(file), file.string());
  for (const char* col : {"cycles", "gear", "roll", "depth_m"})
    if (d.column(col) < 0)
      throw InputError(fmt::format("{}: wear file needs a '{}' column (cycles, gear, roll, depth_m)",
                                   file.string(), col));
  std::set<double> all;
  for (std::size_t i = 0; i < d.rows.size(); ++i) all.insert(d.number(i, "cycles"));
  double n;
  if (cycles) {
    n = *cycles;
    bool found = false;
    for (double v : all) found = found || std::abs(v - n) <= 1e-9 * std::max(1.0, std::abs(n));
    if (!found)
      throw InputError(fmt::format("{}: no rows with cycles = {} (file has {} cycle counts)",
                                   file.string(), n, all.size()));
  } else {
    if (all.size() != 1)
      throw InputError(fmt::format("{}: {} cycle counts in the file: choose one with --cycles",
                                   file.string(), all.size()));
    n = *all.begin();
  }
  std::vector<double> rp, dp, rw, dw;
  const int gear = d.column("gear");
  for (std::size_t i = 0; i < d.rows.size(); ++i) {
    if (std::abs(d.number(i, "cycles") - n) > 1e-9 * std::max(1.0, std::abs(n))) continue;
    const std::string& g = d.rows[i][gear];
    if (g != "pinion" && g != "wheel")
      throw InputError(fmt::format("{}: row {}: gear must be pinion or wheel, got '{}'",
                                   file.string(), i + 2, g));
    (g == "pinion" ? rp : rw).push_back(d.number(i, "roll"));
    (g == "pinion" ? dp : dw).push_back(d.number(i, "depth_m"));
  }
  analytic::WearState s;
  s.cycles = n;
  try {
    if (!rp.empty()) s.pinion = analytic::WearProfile(rp, dp);
    if (!rw.empty()) s.wheel = analytic::WearProfile(rw, dw);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: {}", file.string(), e.what()));
  }
  return s;
}

}  // namespace

void add_mesh_commands(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "mesh", "mesh the gear pair at one pinion rotation (Gmsh): mesh.msh, mesh.png, quality");
  struct Opts {
    std::string case_file, out, element, geometry, far_teeth, wear_file;
    double theta = 0, cycles = -1, synthetic_um = 0, timeout = 600;
    int level = -1, teeth = 0;
    bool no_plot = false;
  };
  static Opts o;
  cmd->add_option("CASE", o.case_file, "case file (TOML)")->required();
  cmd->add_option("--theta", o.theta, "pinion rotation [rad] from the start of contact of pair 0")
      ->required();
  cmd->add_option("--cycles", o.cycles,
                  "wear state after N pinion revolutions: the case's [wear] evolution, or the rows "
                  "of --wear-file with this cycle count")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--wear-file", o.wear_file, "wear CSV: cycles, gear (pinion|wheel), roll, depth_m");
  cmd->add_option("--synthetic-wear-um", o.synthetic_um,
                  "synthetic wear (deepest at the pinion root) of this depth [um], for pictures/tests")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--level", o.level, "mesh-size level (overrides mesh.level)")->check(CLI::Range(0, 12));
  cmd->add_option("--element", o.element, "quad4|quad8|tri3|tri6 (overrides mesh.element)")
      ->check(CLI::IsMember({"quad4", "quad8", "tri3", "tri6"}));
  cmd->add_option("--teeth", o.teeth, "teeth modelled finely (overrides mesh.teeth_modelled)")
      ->check(CLI::Range(3, 10000));
  cmd->add_option("--geometry", o.geometry, "generated|idealised (overrides mesh.geometry)")
      ->check(CLI::IsMember({"generated", "idealised"}));
  cmd->add_option("--far-teeth", o.far_teeth, "coarse|removed (overrides mesh.far_teeth)")
      ->check(CLI::IsMember({"coarse", "removed"}));
  cmd->add_option("--timeout", o.timeout, "Gmsh wall-clock limit [s]")->check(CLI::PositiveNumber);
  cmd->add_option("--out", o.out, "output directory")->required();
  cmd->add_flag("--no-plot", o.no_plot, "skip the matplotlib picture");
  cmd->callback([] {
    Case c = load_case(o.case_file);
    meshing::MeshRequest rq;
    rq.theta = o.theta;
    rq.settings = c.mesh;
    rq.timeout_seconds = o.timeout;
    if (o.level >= 0) rq.settings.level = o.level;
    if (!o.element.empty())
      rq.settings.element = o.element == "quad4"   ? meshing::ElementType::quad4
                            : o.element == "quad8" ? meshing::ElementType::quad8
                            : o.element == "tri3"  ? meshing::ElementType::tri3
                                                   : meshing::ElementType::tri6;
    if (o.teeth > 0) rq.settings.teeth_modelled = o.teeth;
    if (!o.geometry.empty())
      rq.settings.geometry = o.geometry == "generated" ? meshing::ProfileGeometry::generated
                                                       : meshing::ProfileGeometry::idealised;
    if (!o.far_teeth.empty())
      rq.settings.far_teeth =
          o.far_teeth == "coarse" ? meshing::FarTeeth::coarse : meshing::FarTeeth::removed;

    const int sources = (!o.wear_file.empty()) + (o.synthetic_um > 0) +
                        (o.cycles >= 0 && o.wear_file.empty());
    if (sources > 1)
      throw InputError("choose one wear source: --cycles (case's wear evolution), --wear-file "
                       "[--cycles], or --synthetic-wear-um");
    analytic::WearState wear;
    std::string wear_label = "none (healthy)";
    if (!o.wear_file.empty()) {
      wear = read_wear_file(o.wear_file, o.cycles >= 0 ? &o.cycles : nullptr);
      wear_label = fmt::format("{} at N = {:g}", o.wear_file, wear.cycles);
    } else if (o.cycles >= 0) {
      wear = wear_state_at(c, o.cycles);
      wear_label = fmt::format("case wear evolution at N = {:g}", o.cycles);
    } else if (o.synthetic_um > 0) {
      wear = meshing::synthetic_wear(make_gear_pair(c), o.synthetic_um * 1e-6);
      wear_label = fmt::format("synthetic, {:g} um at the pinion root", o.synthetic_um);
    }
    const bool worn = wear_label != "none (healthy)";
    if (worn) rq.wear = &wear;

    const analytic::GearPair pair = make_gear_pair(c);
    std::cout << fmt::format(
        "gearval mesh: case {}, theta {:.9g} rad ({} zone), level {}, {}, {} teeth modelled "
        "({} far teeth), {} profile, wear: {}\n",
        c.name, o.theta, analytic::zone_name(pair.zone(o.theta)), rq.settings.level,
        element_name(rq.settings.element), rq.settings.teeth_modelled,
        rq.settings.far_teeth == meshing::FarTeeth::coarse ? "coarse" : "removed",
        rq.settings.geometry == meshing::ProfileGeometry::generated ? "rack-generated" : "idealised",
        wear_label);

    const meshing::GearPairModel model = meshing::build_gear_pair_mesh(c.gear, rq, c.name);
    for (const auto& w : model.warnings) std::cerr << "gearval: warning: " << w << "\n";
    const auto& q = model.quality;

    const fs::path dir(o.out);
    write_file_atomic(dir / "mesh.msh", meshing::msh_text(model.mesh));
    meshing::write_plot_tables(model, dir);
    CsvTable summary({"theta_rad", "theta_reduced_rad", "level", "element", "elements", "nodes",
                      "quads", "triangles", "min_scaled_jacobian", "max_aspect_ratio",
                      "min_jacobian_ratio", "max_abs_gap_error_m"});
    double worst = 0;
    bool gaps_ok = true;
    for (const auto& p : model.pairs) {
      if (!p.on_flanks) continue;
      const double err = std::abs(p.gap - p.wear_gap);
      worst = std::max(worst, err);
      gaps_ok = gaps_ok && err <= 0.1e-6;
    }
    summary.row().add(model.theta).add(model.theta_reduced).add(rq.settings.level)
        .add(std::string(element_name(rq.settings.element)))
        .add(static_cast<long long>(q.elements)).add(static_cast<long long>(q.nodes))
        .add(static_cast<long long>(q.quad)).add(static_cast<long long>(q.tri))
        .add(q.min_scaled_jacobian).add(q.max_aspect_ratio).add(q.min_jacobian_ratio).add(worst);
    write_file_atomic(dir / "mesh_summary.csv", summary.str());

    std::cout << fmt::format(
        "mesh: {} elements ({} quadrilaterals, {} triangles), {} nodes; min scaled Jacobian {:.3f}, "
        "max aspect ratio {:.2f}, min det J ratio {:.3f}\n",
        q.elements, q.quad, q.tri, q.nodes, q.min_scaled_jacobian, q.max_aspect_ratio,
        q.min_jacobian_ratio);
    std::cout << fmt::format("rotations: pinion {:.9g} rad (theta mod mesh period), wheel {:.9g} rad"
                             "{}\n", model.theta_reduced, model.wheel_rotation,
                             model.wear_closure > 0
                                 ? fmt::format(" (incl. {:.4g} um wear closure)", model.wear_closure * 1e6)
                                 : "");
    for (const auto& p : model.pairs) {
      std::cout << fmt::format("pair {:2d}: {}", p.pair,
                               p.in_contact ? "in contact (kinematics)" : "not in contact ");
      std::cout << fmt::format(", pinion roll {:.5f}, wheel roll {:.5f}", p.kinematics.roll_pinion,
                               p.kinematics.roll_wheel);
      if (p.on_flanks)
        std::cout << fmt::format(", drive-flank gap {:+.3e} m (expected from wear {:+.3e} m)",
                                 p.gap, p.wear_gap);
      else if (p.in_contact)
        std::cout << fmt::format(", contact point off the modelled involutes (undercut), unloaded surfaces "
                                 "{:+.3f} um apart", p.surface_gap * 1e6);
      std::cout << fmt::format("; surfaces {} ({} faces) / {} ({} faces)\n", p.pinion_surface,
                               model.mesh.surfaces.at(p.pinion_surface).size(), p.wheel_surface,
                               model.mesh.surfaces.at(p.wheel_surface).size());
    }
    std::cout << fmt::format("Gmsh: {:.2f} s wall (child process)\n", model.mesh_seconds);
    if (!o.no_plot) {
      const fs::path png = dir / "mesh.png";
      const std::string title = fmt::format("{}  theta = {:.4f} rad ({})  level {}  {}  wear: {}",
                                            c.name, o.theta, analytic::zone_name(pair.zone(o.theta)),
                                            rq.settings.level, element_name(rq.settings.element),
                                            wear_label);
      const std::string cmdline = fmt::format("'{}' '{}' '{}' '{}' --title '{}'", GEARVAL_PYTHON,
                                              GEARVAL_MESH_PLOT_SCRIPT, dir.string(), png.string(),
                                              title);
      if (std::system(cmdline.c_str()) != 0)
        throw ToolError(fmt::format("case {}, theta {}: the mesh plot failed: {}", c.name, o.theta,
                                    cmdline));
      std::cout << "wrote " << (dir / "mesh.msh").string() << ", " << png.string() << "\n";
    } else {
      std::cout << "wrote " << (dir / "mesh.msh").string() << "\n";
    }
    const bool ok = gaps_ok && q.min_signed_area > 0 && q.min_jacobian_ratio > 0;
    if (ok) {
      std::cout << "Mesh OK.\n";
    } else {
      std::cout << fmt::format("Mesh check failed: {}{}\n",
                               gaps_ok ? "" : fmt::format("drive-flank gap error {:.3g} m > 0.1 um ", worst),
                               q.min_jacobian_ratio > 0 ? "" : "non-positive Jacobian");
      throw CommandExit{static_cast<int>(ExitCode::out_of_tolerance)};
    }
  });
}

}  // namespace gearval::cli
