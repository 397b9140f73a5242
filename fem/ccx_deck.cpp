#include "fem/ccx_deck.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "util/error.h"

namespace gearval::fem {

using meshing::ElementType;

const char* plane_name(Plane p) {
  return p == Plane::stress ? "stress" : p == Plane::strain ? "strain" : "slab";
}
PlaneMaterial plane_material(Plane p, double E, double nu) {
  if (p != Plane::stress) return {E, nu};
  return {E * (1 + 2 * nu) / ((1 + nu) * (1 + nu)), nu / (1 + nu)};
}
const char* contact_name(ContactFormulation f) {
  return f == ContactFormulation::node_to_surface ? "node_to_surface" : "surface_to_surface";
}
ContactFormulation contact_for_order(bool quadratic) {
  return quadratic ? ContactFormulation::surface_to_surface : ContactFormulation::node_to_surface;
}

EdgeNodes edge_nodes(ElementType t, int face) {
  const int n = meshing::face_count(t);
  if (face < 1 || face > n) throw InputError(fmt::format("face S{} out of range 1..{}", face, n));
  EdgeNodes e;
  e.a = face - 1;
  e.b = face % n;
  if (t == ElementType::tri6 || t == ElementType::quad8) e.mid = n + face - 1;
  return e;
}

std::string element_name(ElementType t, Plane p) {
  return fmt::format("CP{}{}", p == Plane::slab ? 'S' : 'E', meshing::node_count(t));
}

double signed_area(const meshing::Mesh& mesh, const meshing::Element& e) {
  const int n = meshing::face_count(e.type);
  double a = 0;
  for (int i = 0; i < n; ++i) {
    const auto& p = mesh.nodes.at(e.nodes[i] - 1);
    const auto& q = mesh.nodes.at(e.nodes[(i + 1) % n] - 1);
    a += p.x * q.y - q.x * p.y;
  }
  return 0.5 * a;
}

namespace {

// ccx reads real numbers from fields of at most 20 characters: 13 significant digits fit
// ("-1.234567890123e-03" is 19), far below any mesh tolerance.
std::string real(double v) { return fmt::format("{:.12e}", v); }

void write_id_list(std::string& out, const std::vector<int>& ids) {
  // At most 8 ids per line keeps lines well below ccx's 132-character card limit.
  for (std::size_t i = 0; i < ids.size(); ++i) {
    out += std::to_string(ids[i]);
    out += (i + 1 == ids.size() || (i + 1) % 8 == 0) ? ",\n" : ", ";
  }
}


// Elements grouped by type (one *ELEMENT card per type), all in ELSET EALL; body < 0: all bodies.
void write_elements(std::string& o, const meshing::Mesh& mesh, Plane plane, int body) {
  for (ElementType t : {ElementType::tri3, ElementType::quad4, ElementType::tri6, ElementType::quad8}) {
    bool header = false;
    for (std::size_t i = 0; i < mesh.elements.size(); ++i) {
      const auto& e = mesh.elements[i];
      if (e.type != t || (body >= 0 && e.body != body)) continue;
      if (!header) o += fmt::format("*ELEMENT, TYPE={}, ELSET=EALL\n", element_name(t, plane)), header = true;
      o += std::to_string(i + 1);
      for (int k = 0; k < meshing::node_count(t); ++k) o += ", " + std::to_string(e.nodes[k]);
      o += "\n";
    }
  }
}

// ccx's matrix storage (*FREQUENCY) requires a density; it does not enter the stiffness.
// thickness 0: a 3-D section (a layered deck), no thickness line.
void write_material(std::string& o, Plane plane, double E, double nu, double thickness, bool density) {
  const PlaneMaterial m = plane_material(plane, E, nu);
  o += "*MATERIAL, NAME=STEEL\n";
  if (density) o += "*DENSITY\n7.8e3\n";
  if (plane == Plane::stress)
    o += fmt::format("** plane stress as plane strain: E* = E (1 + 2 nu) / (1 + nu)^2, nu* = nu / (1 + nu) "
                     "of E = {} Pa, nu = {}\n", real(E), real(nu));
  o += "*ELASTIC\n" + real(m.youngs_modulus) + ", " + real(m.poisson_ratio) + "\n";
  o += "*SOLID SECTION, ELSET=EALL, MATERIAL=STEEL\n";
  if (thickness > 0) o += real(thickness) + "\n";
}

}  // namespace

DeckInfo write_deck(const meshing::Mesh& mesh, const DeckSpec& spec) {
  if (mesh.nodes.empty() || mesh.elements.empty()) throw InputError("write_deck: empty mesh");
  if (!(spec.thickness > 0) || !(spec.youngs_modulus > 0) || !(spec.penalty_stiffness > 0))
    throw InputError(fmt::format("write_deck: thickness {} m, E {} Pa and penalty {} Pa/m must be > 0",
                                 spec.thickness, spec.youngs_modulus, spec.penalty_stiffness));
  if (spec.load_steps.empty()) throw InputError("write_deck: no load steps");
  const int nn = static_cast<int>(mesh.nodes.size());

  // Every node must belong to an element: orphan nodes (e.g. spline points) have no stiffness
  // and inflate ccx's arrays.
  std::vector<char> used(nn + 1, 0);
  for (std::size_t i = 0; i < mesh.elements.size(); ++i) {
    const auto& e = mesh.elements[i];
    for (int k = 0; k < meshing::node_count(e.type); ++k) {
      const int id = e.nodes[k];
      if (id < 1 || id > nn)
        throw InputError(fmt::format("write_deck: element {} references node {} (mesh has {})", i + 1, id, nn));
      used[id] = 1;
    }
    const double area = signed_area(mesh, e);
    if (!(area > 0))
      throw InputError(fmt::format(
          "write_deck: element {} is clockwise or degenerate (signed area {:.3e} m^2); ccx needs "
          "counter-clockwise corners", i + 1, area));
  }
  for (int id = 1; id <= nn; ++id)
    if (!used[id]) throw InputError(fmt::format("write_deck: node {} belongs to no element", id));

  auto node_set = [&](const std::string& name) -> const std::vector<int>& {
    auto it = mesh.node_sets.find(name);
    if (it == mesh.node_sets.end() || it->second.empty())
      throw InputError(fmt::format("write_deck: node set '{}' missing or empty", name));
    return it->second;
  };
  auto surface = [&](const std::string& name) -> const std::vector<meshing::Face>& {
    auto it = mesh.surfaces.find(name);
    if (it == mesh.surfaces.end() || it->second.empty())
      throw InputError(fmt::format("write_deck: surface '{}' missing or empty", name));
    for (const auto& f : it->second) {
      if (f.element < 1 || f.element > static_cast<int>(mesh.elements.size()))
        throw InputError(fmt::format("write_deck: surface '{}' names element {}", name, f.element));
      edge_nodes(mesh.elements[f.element - 1].type, f.face);  // range check
    }
    return it->second;
  };

  DeckInfo info;
  info.ref_node = nn + 1;
  info.rot_node = nn + 2;
  info.max_node = nn + 2;
  std::string& o = info.text;
  o.reserve(64 * (mesh.nodes.size() + mesh.elements.size()));
  o += "** gearval CalculiX deck: " + spec.title + "\n";
  o += "** Units: SI (m, N, Pa, N m, rad). 2-D model in z = 0, plane " +
       std::string(plane_name(spec.plane)) + fmt::format(", thickness {} m.\n", real(spec.thickness));
  o += fmt::format("** Contact: {}, frictionless, linear penalty {} Pa/m.\n", contact_name(spec.contact),
                   real(spec.penalty_stiffness));
  o += fmt::format("** Hub reference nodes: REF {} (translations), ROT {} (rotations).\n", info.ref_node,
                   info.rot_node);

  o += "*NODE, NSET=NALL\n";
  for (int i = 0; i < nn; ++i)
    o += fmt::format("{}, {}, {}, 0\n", i + 1, real(mesh.nodes[i].x), real(mesh.nodes[i].y));
  o += fmt::format("*NODE, NSET=HUB_REF\n{}, {}, {}, 0\n", info.ref_node, real(spec.hub.centre_x),
                   real(spec.hub.centre_y));
  o += fmt::format("*NODE, NSET=HUB_ROT\n{}, {}, {}, 0\n", info.rot_node, real(spec.hub.centre_x),
                   real(spec.hub.centre_y));

  write_elements(o, mesh, spec.plane, -1);

  std::set<std::string> sets_needed(spec.fixed_sets.begin(), spec.fixed_sets.end());
  sets_needed.insert(spec.symmetry_x_sets.begin(), spec.symmetry_x_sets.end());
  sets_needed.insert(spec.reaction_sets.begin(), spec.reaction_sets.end());
  sets_needed.insert(spec.displacement_sets.begin(), spec.displacement_sets.end());
  sets_needed.insert(spec.hub.node_set);
  for (const auto& name : sets_needed) {
    o += "*NSET, NSET=" + name + "\n";
    write_id_list(o, node_set(name));
  }
  std::set<std::string> surfaces_needed;
  for (const auto& p : spec.contacts) surfaces_needed.insert(p.slave), surfaces_needed.insert(p.master);
  for (const auto& name : surfaces_needed) {
    o += "*SURFACE, NAME=" + name + ", TYPE=ELEMENT\n";
    for (const auto& f : surface(name)) o += fmt::format("{}, S{}\n", f.element, f.face);
  }

  write_material(o, spec.plane, spec.youngs_modulus, spec.poisson_ratio, spec.thickness, false);
  o += fmt::format("*RIGID BODY, NSET={}, REF NODE={}, ROT NODE={}\n", spec.hub.node_set, info.ref_node,
                   info.rot_node);

  o += "*BOUNDARY\n";
  for (const auto& s : spec.fixed_sets) o += s + ", 1, 2\n";
  for (const auto& s : spec.symmetry_x_sets) o += s + ", 1, 1\n";
  // REF dof 3 and ROT dofs 1-2 have no meaning in the plane; dof 3 of ROT is the z rotation.
  o += fmt::format("{}, 3, 3\n{}, 1, 2\n", info.ref_node, info.rot_node);
  const int hub_node[3] = {info.ref_node, info.ref_node, info.rot_node};
  const int hub_dof[3] = {1, 2, 3};
  for (int d = 0; d < 3; ++d)
    if (d != spec.hub.loaded_dof) o += fmt::format("{}, {}, {}\n", hub_node[d], hub_dof[d], hub_dof[d]);

  if (!spec.contacts.empty()) {
    o += "*SURFACE INTERACTION, NAME=FLANKS\n*SURFACE BEHAVIOR, PRESSURE-OVERCLOSURE=LINEAR\n";
    if (spec.contact == ContactFormulation::node_to_surface)
      // Second value: tension at large clearance, kept negligible (1e-9 E) so open nodes carry
      // no load worth mentioning.
      o += real(spec.penalty_stiffness) + ", " + real(1e-9 * spec.youngs_modulus) + "\n";
    else
      o += real(spec.penalty_stiffness) + "\n";
    const char* type = spec.contact == ContactFormulation::node_to_surface ? "NODE TO SURFACE"
                                                                           : "SURFACE TO SURFACE";
    for (const auto& p : spec.contacts)
      o += fmt::format("*CONTACT PAIR, INTERACTION=FLANKS, TYPE={}\n{}, {}\n", type, p.slave, p.master);
  }

  for (std::size_t s = 0; s < spec.load_steps.size(); ++s) {
    o += fmt::format("** Step {}: hub load {}\n", s + 1, real(spec.load_steps[s]));
    o += "*STEP\n";
    if (spec.residual_ratio > 0) o += "*CONTROLS, PARAMETERS=FIELD\n" + real(spec.residual_ratio) + "\n";
    o += "*STATIC\n" + real(s == 0 ? spec.initial_increment : 1.0) + ", 1.0\n";
    const int node = hub_node[spec.hub.loaded_dof], dof = hub_dof[spec.hub.loaded_dof];
    if (spec.hub.displacement_control)
      o += fmt::format("*BOUNDARY\n{}, {}, {}, {}\n", node, dof, dof, real(spec.load_steps[s]));
    else
      o += fmt::format("*CLOAD\n{}, {}, {}\n", node, dof, real(spec.load_steps[s]));
    // Only the step end is printed: one block per request and step keeps parsing unambiguous.
    o += "*NODE PRINT, NSET=HUB_ROT, FREQUENCY=10000\nU\n";
    o += "*NODE PRINT, NSET=HUB_REF, FREQUENCY=10000\nU\n";
    for (const auto& d : spec.displacement_sets) o += "*NODE PRINT, NSET=" + d + ", FREQUENCY=10000\nU\n";
    for (const auto& r : spec.reaction_sets)
      o += "*NODE PRINT, NSET=" + r + ", TOTALS=YES, FREQUENCY=10000\nRF\n";
    if (spec.contact_output && !spec.contacts.empty()) o += "*CONTACT PRINT, FREQUENCY=10000\nCSTR\n";
    o += "*END STEP\n";
  }
  return info;
}

std::string write_body_deck(const meshing::Mesh& mesh, const BodyDeckSpec& spec) {
  if (!(spec.thickness > 0) || !(spec.youngs_modulus > 0))
    throw InputError(fmt::format("write_body_deck: thickness {} m and E {} Pa must be > 0", spec.thickness,
                                 spec.youngs_modulus));
  std::vector<char> in_body(mesh.nodes.size() + 1, 0);
  std::size_t elements = 0;
  for (std::size_t i = 0; i < mesh.elements.size(); ++i) {
    const auto& e = mesh.elements[i];
    if (e.body != spec.body) continue;
    ++elements;
    if (!(signed_area(mesh, e) > 0))
      throw InputError(fmt::format("write_body_deck: element {} is clockwise or degenerate", i + 1));
    for (int k = 0; k < meshing::node_count(e.type); ++k) in_body.at(e.nodes[k]) = 1;
  }
  if (elements == 0) throw InputError(fmt::format("write_body_deck: the mesh has no element of body {}", spec.body));
  auto check_node = [&](int id, const char* what) {
    if (id < 1 || id >= static_cast<int>(in_body.size()) || !in_body[id])
      throw InputError(fmt::format("write_body_deck: {} node {} is not a node of body {}", what, id, spec.body));
  };
  std::vector<std::vector<int>> clamped;  // per clamp: its nodes on this body
  std::set<int> fixed;
  for (const auto& cl : spec.clamps) {
    auto it = mesh.node_sets.find(cl.set);
    if (it == mesh.node_sets.end() || it->second.empty())
      throw InputError(fmt::format("write_body_deck: node set '{}' missing or empty", cl.set));
    clamped.emplace_back();
    for (int id : it->second)
      if (id >= 1 && id < static_cast<int>(in_body.size()) && in_body[id]) clamped.back().push_back(id), fixed.insert(id);
    if (clamped.back().empty())
      throw InputError(fmt::format("write_body_deck: node set '{}' has no node on body {}", cl.set, spec.body));
  }
  if (fixed.empty()) throw InputError(fmt::format("write_body_deck: body {} is not clamped anywhere", spec.body));
  const int layer = spec.layered ? static_cast<int>(mesh.nodes.size()) : 0;  // id offset of the z = +b/2 layer
  if (spec.layered)
    for (std::size_t i = 0; i < mesh.elements.size(); ++i)
      if (mesh.elements[i].body == spec.body && (mesh.elements[i].type == ElementType::tri6 || mesh.elements[i].type == ElementType::quad8))
        throw InputError("write_body_deck: a layered deck needs linear elements (tri3, quad4)");
  if (spec.layered && spec.plane == Plane::slab)
    throw InputError("write_body_deck: a layered deck is plane stress or strain, not the slab");
  // Each id, and in a layered deck its twin on the back face.
  auto both = [&](const std::vector<int>& ids) {
    std::vector<int> out = ids;
    if (layer)
      for (int id : ids) out.push_back(id + layer);
    return out;
  };
  std::string o;
  o.reserve((layer ? 128 : 64) * (mesh.nodes.size() + elements));
  o += "** gearval CalculiX deck: " + spec.title + "\n";
  if (layer)
    o += "** Units: SI (m, N, Pa, N m, rad). One layer of 3-D elements between z = -b/2 (node ids as the 2-D mesh) and\n"
         "** z = +b/2 (ids + " + std::to_string(layer) + "), z held everywhere: plane " + std::string(plane_name(spec.plane)) +
         fmt::format(", b = {} m; body {} alone, linear. Loads are halved onto the faces.\n", real(spec.thickness), spec.body);
  else
    o += "** Units: SI (m, N, Pa, N m, rad). 2-D model in z = 0, plane " + std::string(plane_name(spec.plane)) +
         fmt::format(", thickness {} m; body {} alone, linear.\n", real(spec.thickness), spec.body);
  o += "*NODE, NSET=NALL\n";
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    if (in_body[i + 1]) {
      if (!layer) {
        o += fmt::format("{}, {}, {}, 0\n", i + 1, real(mesh.nodes[i].x), real(mesh.nodes[i].y));
      } else {
        o += fmt::format("{}, {}, {}, {}\n", i + 1, real(mesh.nodes[i].x), real(mesh.nodes[i].y), real(-0.5 * spec.thickness));
        o += fmt::format("{}, {}, {}, {}\n", i + 1 + layer, real(mesh.nodes[i].x), real(mesh.nodes[i].y),
                         real(0.5 * spec.thickness));
      }
    }
  if (!layer) {
    write_elements(o, mesh, spec.plane, spec.body);
  } else {
    for (ElementType t : {ElementType::tri3, ElementType::quad4}) {
      bool header = false;
      for (std::size_t i = 0; i < mesh.elements.size(); ++i) {
        const auto& e = mesh.elements[i];
        if (e.type != t || e.body != spec.body) continue;
        if (!header) o += fmt::format("*ELEMENT, TYPE={}, ELSET=EALL\n", t == ElementType::tri3 ? "C3D6" : "C3D8"), header = true;
        o += std::to_string(i + 1);
        for (int k = 0; k < meshing::node_count(t); ++k) o += ", " + std::to_string(e.nodes[k]);
        for (int k = 0; k < meshing::node_count(t); ++k) o += ", " + std::to_string(e.nodes[k] + layer);
        o += "\n";
      }
    }
  }
  for (std::size_t k = 0; k < clamped.size(); ++k) {
    o += fmt::format("*NSET, NSET=CLAMP{}\n", k + 1);
    write_id_list(o, both(clamped[k]));
  }
  o += "*NSET, NSET=FIXED\n";
  write_id_list(o, both(std::vector<int>(fixed.begin(), fixed.end())));
  if (!spec.displacement_nodes.empty()) {
    for (int id : spec.displacement_nodes) check_node(id, "watched");
    o += "*NSET, NSET=WATCH\n";  // the front face's: the back's are the same by symmetry
    write_id_list(o, spec.displacement_nodes);
  }
  write_material(o, spec.plane, spec.youngs_modulus, spec.poisson_ratio, layer ? 0.0 : spec.thickness,
                 spec.store_matrix);
  // The stored matrix keeps the fixed nodes' rows (the caller clamps them and takes the
  // reactions from them): ccx stores without factorising, so the free body is no problem. With
  // loads as well, a clamped static step comes first (the check of the matrix path, in the same
  // run) and the matrix step drops its clamp.
  const bool static_step = !spec.store_matrix || !spec.loads.empty();
  const std::string hold_z = layer ? "NALL, 3, 3\n" : "";
  if (static_step) {
    o += "*BOUNDARY\n" + hold_z;
    for (std::size_t k = 0; k < clamped.size(); ++k) {
      const auto& cl = spec.clamps[k];
      if (cl.x || cl.y) o += fmt::format("CLAMP{}, {}, {}\n", k + 1, cl.x ? 1 : 2, cl.y ? 2 : 1);
    }
    o += "*STEP\n*STATIC\n";
    if (!spec.loads.empty()) o += "*CLOAD\n";
    const double share = layer ? 0.5 : 1.0;
    for (const auto& l : spec.loads) {
      check_node(l.node, "loaded");
      for (int id : layer ? std::vector<int>{l.node, l.node + layer} : std::vector<int>{l.node})
        o += fmt::format("{}, 1, {}\n{}, 2, {}\n", id, real(share * l.fx), id, real(share * l.fy));
    }
    if (!spec.displacement_nodes.empty()) o += "*NODE PRINT, NSET=WATCH\nU\n";
    o += "*NODE PRINT, NSET=FIXED, TOTALS=YES\nRF\n";
  }
  if (spec.store_matrix) {
    if (static_step) o += "*END STEP\n*STEP\n*BOUNDARY, OP=NEW\n" + hold_z;
    else o += (layer ? "*BOUNDARY\n" + hold_z : std::string()) + "*STEP\n";
    o += "*FREQUENCY, SOLVER=MATRIXSTORAGE\n1\n";
  }
  o += "*END STEP\n";
  return o;
}

}  // namespace gearval::fem
