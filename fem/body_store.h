// The condensed gear bodies of a case: both gears meshed once (meshing::build_gear_bodies),
// their stiffness assembled by ccx and condensed once (condense_body), kept in memory for the
// process and stored under a content key in a directory that every process of a run (campaign
// jobs, a cluster's tasks) shares: a position then costs only its contact solve.
#pragma once
#include <array>
#include <filesystem>
#include <memory>
#include <string>

#include "analytic/wear_state.h"
#include "fem/condensed_body.h"
#include "fem/fem_problem.h"
#include "meshing/gear_pair_mesh.h"

namespace gearval::fem {

struct CondensedGears {
  std::string key;                   // content key (body_key)
  meshing::GearBodies mesh;          // both bodies' meshes in their reference placement
  std::array<CondensedBody, 2> body; // pinion, wheel
  bool from_store = false;           // read from the store directory (metadata)
  double mesh_s = 0, wall_s = 0;     // meshing, and everything it took to build [s] (metadata)
  double own_rss_mb = 0;             // peak resident memory of the building process [MB] (metadata)
};

struct BodyRequest {
  int level = 3;
  // Worn flanks meshed (fem.wear_representation = "geometry"); nullptr: the healthy bodies.
  const analytic::WearState* worn_geometry = nullptr;
  std::filesystem::path store;       // shared store directory ("" = memory only)
  std::filesystem::path work;        // ccx work directories of a build
  // Keep a build's decks and matrices (else deleted once the bodies are condensed; logs stay).
  bool keep_work = false;
};

// Everything the bodies depend on: gear geometry and material, [mesh] settings and level, plane,
// the worn profile when meshed, the ccx version and the model version.
std::string body_key(const FemProblem& c, const BodyRequest& request);

// The bodies of `request`: from this process's memory, else from the store (checksum verified; a
// corrupt entry is rebuilt), else built (under a lock on the store entry, so two processes do
// not build the same one) and published atomically. Thread-safe.
std::shared_ptr<const CondensedGears> condensed_gears(const FemProblem& c, const BodyRequest& request);

// What is wrong with a store image ("" = its checksum trailer matches its contents).
std::string body_image_problem(const std::filesystem::path& file);

// One row per gear of what the bodies are (deterministic: key, nodes, elements, dofs, load and
// interest nodes, ccx's check), and one of what they cost (metadata), as CSV texts.
std::string bodies_csv(const CondensedGears& p);
std::string bodies_timing_csv(const CondensedGears& p);

// Node ids a body is condensed onto: every node of the drive-side contact surfaces of teeth -1,
// 0, 1 (the loads), and every outer-boundary node that comes within `reach` of the other gear's
// tip circle over a mesh period (with the loads, the interest: coast-side watch nodes).
std::vector<int> contact_load_nodes(const meshing::Mesh& body, const std::string& gear);
std::vector<int> reach_nodes(const meshing::Mesh& body, int gear, const analytic::GearPair& pair, double reach);

}  // namespace gearval::fem
