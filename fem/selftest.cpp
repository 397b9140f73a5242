#include "fem/selftest.h"

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "fem/ccx_runner.h"
#include "fem/condensed_contact.h"
#include "fem/structured_mesh.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/numbers.h"

namespace gearval::fem {

namespace {

// Moment about (cx, cy) of the per-node forces of a "forces" block [N m].
double moment_of(const DatBlock& forces, const meshing::Mesh& m, double cx, double cy) {
  double mz = 0;
  for (std::size_t i = 0; i < forces.ids.size(); ++i) {
    const auto& n = m.nodes.at(forces.ids[i] - 1);
    mz += (n.x - cx) * forces.values[i][1] - (n.y - cy) * forces.values[i][0];
  }
  return mz;
}
// Least squares of p^2 = A - B x^2 over the well-loaded samples (x, p) (the edge node of a
// discretised contact carries a partial, unrepresentative pressure), and Hertz's values for P.
void fit_hertz(const std::vector<std::pair<double, double>>& xp, double radius, double youngs_modulus,
               double poisson_ratio, HertzResult& r) {
  for (const auto& [x, p] : xp) r.max_nodal_pressure = std::max(r.max_nodal_pressure, p);
  double s1 = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [x, p] : xp) {
    if (p < 0.3 * r.max_nodal_pressure) continue;
    const double u = x * x, v = p * p;
    s1 += 1, sx += u, sy += v, sxx += u * u, sxy += u * v;
    ++r.contact_nodes;
  }
  if (r.contact_nodes < 4) throw ToolError(fmt::format("hertz: only {} loaded contact nodes", r.contact_nodes));
  const double slope = (s1 * sxy - sx * sy) / (s1 * sxx - sx * sx);
  const double icept = (sy - slope * sx) / s1;
  r.peak_pressure = std::sqrt(icept);
  r.half_width = std::sqrt(icept / -slope);
  r.exact_half_width = std::sqrt(8 * r.load_per_length * radius * (1 - poisson_ratio * poisson_ratio) /
                                 (pi * youngs_modulus));
  r.exact_peak_pressure = 2 * r.load_per_length / (pi * r.exact_half_width);
}

// Bodies 30 R / 100 wide and deep: large against the contact half-width (~0.1 R / 10 here), so
// the half-space assumption of Hertz holds to well below the 3 % test tolerance.
constexpr double hertz_body_size = 0.3, hertz_thickness = 1e-3;

}  // namespace

AnnulusResult annulus_torsion(const std::filesystem::path& dir, double a, double b, double t, double torque,
                              double youngs_modulus, double poisson_ratio, int radial, int circumferential,
                              bool quadratic) {
  const meshing::Mesh mesh = annulus_mesh(a, b, radial, circumferential, quadratic);
  DeckSpec spec;
  spec.title = fmt::format("annulus torsion self-test a={} b={} t={} T={}", a, b, t, torque);
  spec.plane = Plane::stress;
  spec.thickness = t;
  spec.youngs_modulus = youngs_modulus;
  spec.poisson_ratio = poisson_ratio;
  spec.penalty_stiffness = youngs_modulus;  // unused: no contact
  spec.fixed_sets = {"rim"};
  spec.hub = {"hub", 0.0, 0.0, 2, false};
  spec.load_steps = {torque};
  spec.reaction_sets = {"rim"};
  const DeckInfo deck = write_deck(mesh, spec);

  CcxJob job;
  job.name = "annulus";
  job.dir = dir;
  job.deck = deck.text;
  job.timeout_s = 120;
  job.expected = {{"displacements", "HUB_ROT", 1.0, 1, 3},
                  {"forces", "RIM", 1.0, static_cast<int>(mesh.node_sets.at("rim").size()), 3}};
  const CcxRun run = run_ccx(job);
  AnnulusResult r;
  r.rotation = run.dat.find("displacements", "HUB_ROT", 1.0)->values[0][2];
  const double shear_modulus = youngs_modulus / (2 * (1 + poisson_ratio));
  r.exact_rotation = torque / (4 * pi * shear_modulus * t) * (1 / (a * a) - 1 / (b * b));
  r.rim_moment = moment_of(*run.dat.find("forces", "RIM", 1.0), mesh, 0, 0);
  r.nodes = deck.max_node;
  return r;
}

BeamResult beam_bending(const std::filesystem::path& dir, double length, double depth, double t, double moment,
                        double youngs_modulus, double poisson_ratio, int cells_x, int cells_y, Plane plane) {
  const meshing::Mesh mesh = beam_mesh(length, depth, cells_x, cells_y, true);
  BodyDeckSpec spec;
  spec.title = fmt::format("beam bending self-test L={} d={} t={} M={} plane {}", length, depth, t, moment,
                           plane_name(plane));
  spec.plane = plane;
  spec.thickness = t;
  spec.youngs_modulus = youngs_modulus;
  spec.poisson_ratio = poisson_ratio;
  spec.body = 0;
  spec.clamps = {Clamp{"left", true, false}, Clamp{"centre", false, true}};
  spec.store_matrix = false;
  // Edge k of the loaded end runs over the nodes 2k, 2k + 1, 2k + 2 (bottom to top), h long:
  // Simpson's rule integrates the quadratic shape functions times the linear traction exactly.
  const double I = t * depth * depth * depth / 12, h = depth / cells_y;
  const auto& right = mesh.node_sets.at("right");
  std::map<int, double> fx;
  for (int k = 0; k < cells_y; ++k)
    for (int q = 0; q < 3; ++q) {
      const int node = right.at(2 * k + q);
      const double y = mesh.nodes.at(node - 1).y;
      fx[node] += (q == 1 ? 4.0 : 1.0) / 6.0 * h * t * (-moment * y / I);
    }
  for (const auto& [node, f] : fx) spec.loads.push_back({node, f, 0.0});
  const int watched = mesh.node_sets.at("right").at(cells_y);
  spec.displacement_nodes = {watched};
  CcxJob job;
  job.name = "beam";
  job.dir = dir;
  job.deck = write_body_deck(mesh, spec);
  job.timeout_s = 120;
  job.expected = {{"displacements", "WATCH", 1.0, 1, 3}};
  const CcxRun run = run_ccx(job);
  BeamResult r;
  r.deflection = run.dat.find("displacements", "WATCH", 1.0)->values.at(0)[1];
  r.plane_stress = moment * length * length / (2 * youngs_modulus * I);
  r.plane_strain = r.plane_stress * (1 - poisson_ratio * poisson_ratio);
  return r;
}

HertzResult hertz_line_contact(const std::filesystem::path& dir, double radius, double approach,
                               double youngs_modulus, double poisson_ratio, double size_at_contact,
                               double penalty_factor, ContactFormulation contact) {
  const double width = hertz_body_size * radius, height = hertz_body_size * radius, t = hertz_thickness;
  const meshing::Mesh mesh = hertz_mesh(radius, width, height, size_at_contact, 60, 40);
  DeckSpec spec;
  spec.title = fmt::format("Hertz line contact self-test R={} approach={}", radius, approach);
  spec.plane = Plane::strain;
  spec.thickness = t;
  spec.youngs_modulus = youngs_modulus;
  spec.poisson_ratio = poisson_ratio;
  spec.contact = contact;
  spec.penalty_stiffness = penalty_factor * youngs_modulus / size_at_contact;
  spec.contacts = {{"cylinder", "flat"}};
  spec.fixed_sets = {"bottom"};
  spec.symmetry_x_sets = {"symmetry"};
  spec.hub = {"top", 0.0, height, 1, true};
  spec.load_steps = {-approach};
  spec.reaction_sets = {"bottom"};
  const DeckInfo deck = write_deck(mesh, spec);

  CcxJob job;
  job.name = "hertz";
  job.dir = dir;
  job.deck = deck.text;
  job.timeout_s = 300;
  const bool s2s = contact == ContactFormulation::surface_to_surface;
  // N2S prints (slave node, press, tang1, tang2); S2S prints (element, face, press, ...) per
  // slave integration point.
  job.expected = {{"total force", "BOTTOM", 1.0, 1, 3}, {"contact stress", "", 1.0, 1, s2s ? 4 : 3}};
  const CcxRun run = run_ccx(job);

  HertzResult r;
  r.load_per_length = 2 * run.dat.find("total force", "BOTTOM", 1.0)->values[0][1] / t;  // half model
  const DatBlock& cs = *run.dat.find("contact stress", "", 1.0);
  // Pressure samples: N2S per 2-D node (front and back expanded nodes carry the same value),
  // S2S per slave element (mean over its integration points, placed at the edge midpoint).
  std::map<int, std::pair<double, int>> acc_by_id;
  const auto expansion = s2s ? std::map<int, int>{} : parse_expansion_map(read_file(dir / "job.12d"));
  for (std::size_t i = 0; i < cs.ids.size(); ++i) {
    int id = cs.ids[i];
    if (!s2s) {
      auto it = expansion.find(id);
      if (it == expansion.end()) throw ToolError(fmt::format("hertz: contact node {} not in job.12d", id));
      id = it->second;
    }
    auto& acc = acc_by_id[id];
    acc.first += cs.values[i][s2s ? 1 : 0];
    acc.second += 1;
  }
  std::vector<std::pair<double, double>> xp;  // (x, p)
  for (const auto& [id, acc] : acc_by_id) {
    const double p = acc.first / acc.second;
    double x = 0;
    if (s2s) {
      const auto& e = mesh.elements.at(id - 1);
      const auto en = edge_nodes(e.type, 1);
      x = 0.5 * (mesh.nodes.at(e.nodes[en.a] - 1).x + mesh.nodes.at(e.nodes[en.b] - 1).x);
    } else {
      x = mesh.nodes.at(id - 1).x;
    }
    if (p > 0) xp.push_back({x, p});
  }
  fit_hertz(xp, radius, youngs_modulus, poisson_ratio, r);
  return r;
}

HertzResult hertz_line_contact_condensed(const std::filesystem::path& dir, double radius, double load_per_length,
                                         double youngs_modulus, double poisson_ratio, double size_at_contact,
                                         bool finite_sliding, bool mortar) {
  const double width = hertz_body_size * radius, height = hertz_body_size * radius, t = hertz_thickness;
  const meshing::Mesh mesh = hertz_mesh(radius, width, height, size_at_contact, 60, 40);
  CondensedRequest rq;
  rq.name = "hertz (condensed)";
  rq.dir = dir;
  rq.plane = Plane::strain;
  rq.thickness = t;
  rq.youngs_modulus = youngs_modulus;
  rq.poisson_ratio = poisson_ratio;
  rq.body_names = {"cylinder", "block"};
  rq.clamps = {std::vector<Clamp>{{"top", true, true}, {"symmetry", true, false}},
               std::vector<Clamp>{{"bottom", true, true}, {"symmetry", true, false}}};
  rq.mode.rotation = false;
  rq.mode.direction = {0.0, -1.0};
  rq.pairs = {{"cylinder", "flat", 0}};
  rq.loads = {0.5 * load_per_length * t};  // half model
  rq.timeout_s = 300;
  rq.finite_sliding = finite_sliding;
  rq.mortar = mortar;
  const CondensedResult c = solve_condensed(mesh, rq);

  HertzResult r;
  for (const auto& f : c.support_forces) r.load_per_length += 2 * f[1] / t;  // RF: the support on the block
  // Pressure at a slave node: its force over its tributary length (half an edge on either side).
  std::map<int, double> trib;
  for (const auto& f : mesh.surfaces.at("cylinder")) {
    const auto& e = mesh.elements.at(f.element - 1);
    const auto en = edge_nodes(e.type, f.face);
    const auto &A = mesh.nodes.at(e.nodes[en.a] - 1), &B = mesh.nodes.at(e.nodes[en.b] - 1);
    const double L = std::hypot(B.x - A.x, B.y - A.y);
    trib[e.nodes[en.a]] += L / 2, trib[e.nodes[en.b]] += L / 2;
  }
  std::map<double, int> node_at_x;
  for (const auto& [id, L] : trib) node_at_x[mesh.nodes.at(id - 1).x] = id;
  const auto& st = c.states.at(0);
  std::vector<std::pair<double, double>> xp;
  for (std::size_t i = 0; i < st.force.size(); ++i) {
    if (!(st.force[i] > 0)) continue;
    const double x = st.position[i][0];
    xp.push_back({x, st.force[i] / (trib.at(node_at_x.at(x)) * t)});
  }
  fit_hertz(xp, radius, youngs_modulus, poisson_ratio, r);
  return r;
}

}  // namespace gearval::fem
