// Condensed contact solver pieces that need no ccx: the contact QP (against hand solutions and an
// exhaustive active-set search), the stored-stiffness reader and the one-body deck writer.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <random>
#include <stdexcept>

#include "fem/ccx_deck.h"
#include "fem/condensed_contact.h"
#include "meshing/mesh_model.h"
#include "tolerance.h"
#include "util/error.h"

using namespace gearval::fem;
using gearval::test::near;

TEST_CASE("Contact QP: two independent springs, one with an initial gap", "[fem][condensed]") {
  // Two contacts at lever arm r on a rotating hub, compliances c1, c2 [m/N]; the second starts
  // delta open. F = T / r. One contact carries all while c1 F <= delta; then both share it:
  // l1 = (c2 F + delta) / (c1 + c2), l2 = (c1 F - delta) / (c1 + c2), theta = c1 l1 / r.
  const double r = 0.04, c1 = 2e-9, c2 = 3e-9;
  Eigen::MatrixXd A(2, 2);
  A << c1, 0, 0, c2;
  Eigen::VectorXd a(2);
  a << -r, -r;
  SECTION("gap stays open") {
    Eigen::VectorXd g0(2);
    g0 << 0, 5e-6;
    const double T = 40, F = T / r;  // c1 F = 2 um < 5 um
    const auto q = solve_contact_qp(A, g0, a, T);
    CHECK(q.force[0] == near(F, 1e-12));
    CHECK(q.force[1] == 0);
    CHECK(q.rotation == near(c1 * F / r, 1e-12));
    CHECK(q.gap[1] == near(5e-6 - c1 * F, 1e-9));
  }
  SECTION("gap closes") {
    Eigen::VectorXd g0(2);
    g0 << 0, 1e-6;
    const double T = 200, F = T / r;  // c1 F = 10 um > 1 um
    const auto q = solve_contact_qp(A, g0, a, T);
    CHECK(q.force[0] == near((c2 * F + 1e-6) / (c1 + c2), 1e-12));
    CHECK(q.force[1] == near((c1 * F - 1e-6) / (c1 + c2), 1e-12));
    CHECK(q.rotation == near(c1 * q.force[0] / r, 1e-12));
    CHECK(std::abs(q.gap[0]) + std::abs(q.gap[1]) == 0);
  }
  SECTION("nothing can carry the torque") {
    Eigen::VectorXd g0 = Eigen::VectorXd::Zero(2);
    CHECK_THROWS_AS(solve_contact_qp(A, g0, -a, 10), std::runtime_error);
  }
}

TEST_CASE("Contact QP agrees with an exhaustive search over active sets", "[fem][condensed]") {
  // Random SPD compliance (coupled contacts), random gaps: the KKT point is unique, so the
  // active set whose equality solution has l >= 0 and loaded gaps >= 0 is the answer.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const int m = 7;
    Eigen::MatrixXd L = Eigen::MatrixXd::Zero(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j <= i; ++j) L(i, j) = 1e-5 * (u(rng) - 0.3);
    Eigen::MatrixXd A = L * L.transpose() + 1e-10 * Eigen::MatrixXd::Identity(m, m);
    Eigen::VectorXd g0(m), a(m);
    for (int i = 0; i < m; ++i) g0[i] = 4e-6 * u(rng), a[i] = -(0.03 + 0.02 * u(rng));
    const double T = 300;
    const auto q = solve_contact_qp(A, g0, a, T);
    int found = 0;
    for (int set = 1; set < (1 << m); ++set) {
      std::vector<int> F;
      for (int i = 0; i < m; ++i)
        if (set >> i & 1) F.push_back(i);
      const int n = static_cast<int>(F.size());
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + 1, n + 1);
      Eigen::VectorXd rhs(n + 1);
      for (int p = 0; p < n; ++p) {
        for (int s = 0; s < n; ++s) K(p, s) = A(F[p], F[s]);
        K(p, n) = K(n, p) = a[F[p]];
        rhs[p] = -g0[F[p]];
      }
      rhs[n] = -T;
      const Eigen::VectorXd x = K.fullPivLu().solve(rhs);
      Eigen::VectorXd l = Eigen::VectorXd::Zero(m);
      for (int p = 0; p < n; ++p) l[F[p]] = x[p];
      const Eigen::VectorXd g = A * l + g0 + x[n] * a;
      if ((l.array() >= -1e-9).all() && (g.array() >= -1e-15).all()) {
        ++found;
        INFO("trial " << trial << " set " << set);
        for (int i = 0; i < m; ++i) CHECK(q.force[i] == near(l[i], 1e-7, 1e-6));
        CHECK(q.rotation == near(x[n], 1e-9));
      }
    }
    CHECK(found >= 1);
  }
}

TEST_CASE("Stored stiffness reader: ccx's job.sti / job.dof", "[fem][condensed]") {
  const auto s = parse_stored_stiffness("1 1  2.0e9\n1 2 -1.0e9\n2 2  3.0e9\n", "4.1\n4.2\n", "job");
  REQUIRE(s.dofs.size() == 2);
  CHECK(s.dofs[1][0] == 4);
  CHECK(s.dofs[1][1] == 2);
  REQUIRE(s.upper.size() == 3);
  CHECK(s.upper[1].row() == 0);
  CHECK(s.upper[1].col() == 1);
  CHECK(s.upper[1].value() == -1e9);
  using gearval::InputError;
  CHECK_THROWS_WITH(parse_stored_stiffness("1 1 2\n", "4.1\n4.2\n", "job"),
                    Catch::Contains("no diagonal entry for row 2"));
  CHECK_THROWS_WITH(parse_stored_stiffness("2 1 2\n", "4.1\n4.2\n", "job"), Catch::Contains("job.sti line 1"));
  CHECK_THROWS_WITH(parse_stored_stiffness("1 1 2\n", "4,1\n", "job"), Catch::Contains("job.dof line 1"));
  CHECK_THROWS_AS(parse_stored_stiffness("", "", "job"), InputError);
}

TEST_CASE("One-body deck: matrix storage or a loaded static step, that body's nodes only", "[fem][condensed]") {
  using gearval::meshing::Element;
  using gearval::meshing::ElementType;
  gearval::meshing::Mesh m;
  // Two unit squares, bodies 0 and 1, sharing no node.
  m.nodes = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0}, {3, 0}, {3, 1}, {2, 1}};
  Element e0, e1;
  e0.type = e1.type = ElementType::quad4;
  e0.nodes = {1, 2, 3, 4};
  e1.nodes = {5, 6, 7, 8};
  e0.body = 0, e1.body = 1;
  m.elements = {e0, e1};
  m.node_sets["bore1"] = {5, 6};
  BodyDeckSpec spec;
  spec.title = "unit";
  spec.thickness = 0.014, spec.youngs_modulus = 210e9, spec.poisson_ratio = 0.3;
  spec.body = 1;
  spec.clamps = {{"bore1", true, true}};
  const std::string k = write_body_deck(m, spec);
  CHECK(k.find("*FREQUENCY, SOLVER=MATRIXSTORAGE") != std::string::npos);
  CHECK(k.find("*DENSITY") != std::string::npos);
  CHECK(k.find("\n1, ") == std::string::npos);  // node 1 belongs to body 0
  CHECK(k.find("\n7, ") != std::string::npos);
  spec.store_matrix = false;
  spec.loads = {{7, 10.0, -20.0}};
  spec.displacement_nodes = {7};
  const std::string st = write_body_deck(m, spec);
  CHECK(st.find("*CLOAD\n7, 1, 1.000000000000e+01\n7, 2, -2.000000000000e+01\n") != std::string::npos);
  CHECK(st.find("*NODE PRINT, NSET=FIXED, TOTALS=YES\nRF") != std::string::npos);
  CHECK(st.find("*BOUNDARY\nCLAMP1, 1, 2\n") != std::string::npos);
  CHECK(k.find("*BOUNDARY") == std::string::npos);  // the stored matrix is unconstrained
  CHECK(st.find("*FREQUENCY") == std::string::npos);
  spec.loads = {{2, 1.0, 0.0}};  // a node of the other body
  CHECK_THROWS_WITH(write_body_deck(m, spec), Catch::Contains("loaded node 2 is not a node of body 1"));
  spec.loads.clear();
  spec.clamps = {{"nope", true, true}};
  CHECK_THROWS_AS(write_body_deck(m, spec), gearval::InputError);
}
