// Deck writer: element names, faces, orientation checks, reference-node numbering, number widths.
#include <catch2/catch.hpp>

#include <fmt/format.h>
#include <sstream>

#include "fem/ccx_deck.h"
#include "fem/structured_mesh.h"
#include "tolerance.h"
#include "util/error.h"

using namespace gearval::fem;
using gearval::meshing::ElementType;
using gearval::meshing::Mesh;

namespace {
DeckSpec basic_spec() {
  DeckSpec s;
  s.title = "unit";
  s.thickness = 0.014;
  s.youngs_modulus = 210e9;
  s.poisson_ratio = 0.3;
  s.penalty_stiffness = 1e16;
  s.fixed_sets = {"rim"};
  s.hub = {"hub", 0.0, 0.0, 2, false};
  s.load_steps = {271.8, 302.0, 332.2};
  s.reaction_sets = {"rim"};
  return s;
}
int count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto p = text.find(needle); p != std::string::npos; p = text.find(needle, p + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("Edge S-numbers follow the CalculiX face convention", "[fem][deck]") {
  // quads: S1 = 1-2, S2 = 2-3, S3 = 3-4, S4 = 4-1; triangles S3 = 3-1; mid nodes 5.. / 4..
  CHECK(edge_nodes(ElementType::quad4, 4).a == 3);
  CHECK(edge_nodes(ElementType::quad4, 4).b == 0);
  CHECK(edge_nodes(ElementType::quad4, 4).mid == -1);
  CHECK(edge_nodes(ElementType::tri3, 3).b == 0);
  CHECK(edge_nodes(ElementType::quad8, 2).mid == 5);
  CHECK(edge_nodes(ElementType::tri6, 3).mid == 5);
  CHECK_THROWS_AS(edge_nodes(ElementType::tri3, 4), gearval::InputError);
  // Plane stress runs on ccx's plane-strain elements (with E*, nu*); its CPS elements are the slab.
  CHECK(element_name(ElementType::quad8, Plane::stress) == "CPE8");
  CHECK(element_name(ElementType::tri3, Plane::strain) == "CPE3");
  CHECK(element_name(ElementType::quad4, Plane::slab) == "CPS4");
}

TEST_CASE("Deck: units header, plane element names, hub nodes max+1/max+2, steps", "[fem][deck]") {
  const Mesh m = annulus_mesh(0.02, 0.04, 2, 8, false);
  const DeckInfo d = write_deck(m, basic_spec());
  const int n = static_cast<int>(m.nodes.size());
  CHECK(d.ref_node == n + 1);
  CHECK(d.rot_node == n + 2);
  CHECK(d.text.find("Units: SI") != std::string::npos);
  CHECK(count(d.text, "*ELEMENT, TYPE=CPE4") == 1);
  // Plane stress: E* = E (1 + 2 nu) / (1 + nu)^2, nu* = nu / (1 + nu) of basic_spec's E, nu.
  {
    const auto spec = basic_spec();
    const double E = spec.youngs_modulus, nu = spec.poisson_ratio;
    const PlaneMaterial pm = plane_material(Plane::stress, E, nu);
    CHECK(pm.youngs_modulus == Approx(E * (1 + 2 * nu) / ((1 + nu) * (1 + nu))).epsilon(1e-15));
    CHECK(pm.poisson_ratio == Approx(nu / (1 + nu)).epsilon(1e-15));
    CHECK(d.text.find(fmt::format("*ELASTIC\n{:.12e}, {:.12e}\n", pm.youngs_modulus, pm.poisson_ratio)) != std::string::npos);
    for (Plane p : {Plane::strain, Plane::slab}) {
      CHECK(plane_material(p, E, nu).youngs_modulus == E);
      CHECK(plane_material(p, E, nu).poisson_ratio == nu);
    }
  }
  CHECK(count(d.text, "*STEP") == 3);
  CHECK(d.text.find(fmt::format("*RIGID BODY, NSET=hub, REF NODE={}, ROT NODE={}", n + 1, n + 2)) != std::string::npos);
  // The torque goes on dof 3 of the ROT node; the other hub dofs are fixed.
  CHECK(d.text.find(fmt::format("*CLOAD\n{}, 3, 3.020000000000e+02", n + 2)) != std::string::npos);
  CHECK(d.text.find(fmt::format("{}, 1, 1\n{}, 2, 2\n", n + 1, n + 1)) != std::string::npos);
  // Every real field fits ccx's 20-character read.
  std::istringstream in(d.text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("**", 0) == 0) continue;
    std::stringstream ls(line);
    std::string field;
    while (std::getline(ls, field, ',')) CHECK(field.size() <= 20);
  }
  // No *CONTROLS unless asked: ccx's own Newton tolerance.
  CHECK(count(d.text, "*CONTROLS") == 0);
  {
    auto c = basic_spec();
    c.residual_ratio = 0.05;
    c.initial_increment = 0.25;
    const std::string t = write_deck(m, c).text;
    // R_n^alpha in every step (ccx reads it per step); the first increment only in step 1.
    CHECK(count(t, "*CONTROLS, PARAMETERS=FIELD\n5.000000000000e-02\n*STATIC\n") == 3);
    CHECK(count(t, "*STATIC\n2.500000000000e-01, 1.0\n") == 1);
    CHECK(count(t, "*STATIC\n1.000000000000e+00, 1.0\n") == 2);
  }
  // Plane strain option.
  auto s = basic_spec();
  s.plane = Plane::strain;
  CHECK(write_deck(annulus_mesh(0.02, 0.04, 2, 8, true), s).text.find("*ELEMENT, TYPE=CPE8") != std::string::npos);
}

TEST_CASE("Deck: contact surfaces from element edges, formulation and penalty lines", "[fem][deck]") {
  const Mesh m = hertz_mesh(0.01, 0.003, 0.003, 1e-5, 10, 6);
  auto s = basic_spec();
  s.fixed_sets = {"bottom"};
  s.symmetry_x_sets = {"symmetry"};
  s.hub = {"top", 0.0, 0.003, 1, true};
  s.reaction_sets = {"bottom"};
  s.contacts = {{"cylinder", "flat"}};
  s.load_steps = {-1e-6};
  const std::string n2s = write_deck(m, s).text;
  CHECK(n2s.find("*SURFACE, NAME=cylinder, TYPE=ELEMENT\n1, S1\n2, S1\n") != std::string::npos);
  CHECK(n2s.find("*SURFACE, NAME=flat, TYPE=ELEMENT\n61, S4\n") != std::string::npos);
  CHECK(n2s.find("TYPE=NODE TO SURFACE\ncylinder, flat\n") != std::string::npos);
  CHECK(n2s.find("*BOUNDARY\n" + std::to_string(m.nodes.size() + 1) + ", 2, 2, -1.000000000000e-06") != std::string::npos);
  // N2S: K and a small tension; S2S: K only.
  CHECK(n2s.find("PRESSURE-OVERCLOSURE=LINEAR\n1.000000000000e+16, 2.100000000000e+02\n") != std::string::npos);
  s.contact = ContactFormulation::surface_to_surface;
  const std::string s2s = write_deck(m, s).text;
  CHECK(s2s.find("PRESSURE-OVERCLOSURE=LINEAR\n1.000000000000e+16\n") != std::string::npos);
  CHECK(s2s.find("TYPE=SURFACE TO SURFACE") != std::string::npos);
  // The contact edges really are the touching boundary: S1 of the cylinder's first element runs
  // from the contact point along y ~ 0, S4 of the block's too.
  const auto& e = m.elements[0];
  const auto en = edge_nodes(e.type, 1);
  CHECK(m.nodes[e.nodes[en.a] - 1].y == Approx(0).margin(1e-12));
  CHECK(m.nodes[e.nodes[en.b] - 1].y < 1e-8);
  const auto& f = m.elements[60];
  const auto fn = edge_nodes(f.type, 4);
  CHECK(m.nodes[f.nodes[fn.a] - 1].y == Approx(0).margin(1e-15));
  CHECK(m.nodes[f.nodes[fn.b] - 1].y == Approx(0).margin(1e-15));
  CHECK(contact_for_order(false) == ContactFormulation::node_to_surface);
  CHECK(contact_for_order(true) == ContactFormulation::surface_to_surface);
}

TEST_CASE("Deck: clockwise elements, orphan nodes and missing sets are rejected", "[fem][deck]") {
  Mesh m = annulus_mesh(0.02, 0.04, 2, 8, false);
  CHECK(signed_area(m, m.elements[0]) > 0);
  Mesh cw = m;
  std::swap(cw.elements[3].nodes[1], cw.elements[3].nodes[3]);
  CHECK(signed_area(cw, cw.elements[3]) < 0);
  CHECK_THROWS_WITH(write_deck(cw, basic_spec()), Catch::Contains("element 4 is clockwise"));
  Mesh orphan = m;
  orphan.nodes.push_back({1.0, 1.0});
  CHECK_THROWS_WITH(write_deck(orphan, basic_spec()), Catch::Contains("belongs to no element"));
  auto s = basic_spec();
  s.fixed_sets = {"wheel_bore"};
  CHECK_THROWS_WITH(write_deck(m, s), Catch::Contains("node set 'wheel_bore' missing"));
  s = basic_spec();
  s.contacts = {{"a", "b"}};
  CHECK_THROWS_WITH(write_deck(m, s), Catch::Contains("surface 'a' missing"));
  Mesh badface = m;
  badface.surfaces["a"] = {{1, 5}};
  badface.surfaces["b"] = {{2, 1}};
  CHECK_THROWS_AS(write_deck(badface, s), gearval::InputError);
}
