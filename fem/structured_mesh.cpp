#include "fem/structured_mesh.h"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <map>

#include "util/error.h"
#include "util/numbers.h"

namespace gearval::fem {

using meshing::Element;
using meshing::ElementType;
using meshing::Mesh;

std::vector<double> graded_points(double length, double h0, int n) {
  if (!(h0 > 0) || n < 1 || h0 * n > length * (1 + 1e-12))
    throw InputError(fmt::format("graded_points: need h0 * n <= length (h0 {}, n {}, length {})", h0, n, length));
  // Ratio q with h0 (q^n - 1)/(q - 1) = length, by bisection (the sum grows with q).
  double lo = 1.0, hi = 2.0;
  auto total = [&](double q) { return std::abs(q - 1) < 1e-14 ? h0 * n : h0 * (std::pow(q, n) - 1) / (q - 1); };
  while (total(hi) < length) hi *= 2;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (total(mid) > length ? hi : lo) = mid;
  }
  std::vector<double> x(n + 1, 0.0);
  double h = h0;
  for (int i = 1; i <= n; ++i, h *= lo) x[i] = x[i - 1] + h;
  x[n] = length;
  return x;
}

namespace {

// Adds a structured block of ni x nj quads on a point map P(u, v), u in [0, ni], v in [0, nj]
// (half steps give mid-edge nodes). `periodic_v` joins v = nj to v = 0. The corner order
// (u,v) -> (u+1,v) -> (u+1,v+1) -> (u,v+1) is used when `forward`, else its mirror.
struct Block {
  std::map<std::pair<int, int>, int> ids;  // doubled index (2u, 2v) -> node id
  int ni = 0, nj = 0;
  bool periodic = false;
  int id(int u2, int v2) const {
    if (periodic) v2 %= 2 * nj;
    return ids.at({u2, v2});
  }
};

Block add_block(Mesh& m, int ni, int nj, bool quadratic, bool periodic_v, bool forward, int body,
                const std::function<meshing::Node(double, double)>& P) {
  Block b;
  b.ni = ni, b.nj = nj, b.periodic = periodic_v;
  const int vmax = periodic_v ? 2 * nj - 1 : 2 * nj;
  const int step = quadratic ? 1 : 2;
  for (int v2 = 0; v2 <= vmax; v2 += step)
    for (int u2 = 0; u2 <= 2 * ni; u2 += step) {
      if (u2 % 2 && v2 % 2) continue;  // cell centres are not quad8 nodes
      m.nodes.push_back(P(0.5 * u2, 0.5 * v2));
      b.ids[{u2, v2}] = static_cast<int>(m.nodes.size());
    }
  for (int j = 0; j < nj; ++j)
    for (int i = 0; i < ni; ++i) {
      Element e;
      e.type = quadratic ? ElementType::quad8 : ElementType::quad4;
      e.body = body;
      // corners in doubled indices
      std::array<std::pair<int, int>, 4> c = {{{2 * i, 2 * j}, {2 * i + 2, 2 * j}, {2 * i + 2, 2 * j + 2}, {2 * i, 2 * j + 2}}};
      if (!forward) std::swap(c[1], c[3]);
      for (int k = 0; k < 4; ++k) e.nodes[k] = b.id(c[k].first, c[k].second);
      if (quadratic)
        for (int k = 0; k < 4; ++k) {
          const auto& p = c[k];
          const auto& q = c[(k + 1) % 4];
          e.nodes[4 + k] = b.id((p.first + q.first) / 2, (p.second + q.second) / 2);
        }
      m.elements.push_back(e);
    }
  return b;
}

}  // namespace

Mesh annulus_mesh(double a, double b, int radial, int circumferential, bool quadratic) {
  if (!(a > 0 && b > a) || radial < 1 || circumferential < 3)
    throw InputError(fmt::format("annulus_mesh: need 0 < a < b and enough cells (a {}, b {})", a, b));
  Mesh m;
  const Block blk = add_block(m, radial, circumferential, quadratic, true, true, 0, [&](double u, double v) {
    const double r = a + (b - a) * u / radial, t = 2 * pi * v / circumferential;
    return meshing::Node{r * std::cos(t), r * std::sin(t)};
  });
  const int step = quadratic ? 1 : 2;
  for (int v2 = 0; v2 < 2 * circumferential; v2 += step) {
    m.node_sets["hub"].push_back(blk.id(0, v2));
    m.node_sets["rim"].push_back(blk.id(2 * radial, v2));
  }
  for (std::size_t i = 0; i < m.elements.size(); ++i) m.element_sets["annulus"].push_back(static_cast<int>(i + 1));
  return m;
}

Mesh beam_mesh(double length, double depth, int cells_x, int cells_y, bool quadratic) {
  if (!(length > 0 && depth > 0) || cells_x < 1 || cells_y < 2 || cells_y % 2)
    throw InputError(fmt::format("beam_mesh: need a positive size and an even cells_y (got {})", cells_y));
  Mesh m;
  const Block blk = add_block(m, cells_x, cells_y, quadratic, false, true, 0, [&](double u, double v) {
    return meshing::Node{length * u / cells_x, depth * (v / cells_y - 0.5)};
  });
  const int step = quadratic ? 1 : 2;
  for (int v2 = 0; v2 <= 2 * cells_y; v2 += step) {
    m.node_sets["left"].push_back(blk.id(0, v2));
    m.node_sets["right"].push_back(blk.id(2 * cells_x, v2));
  }
  m.node_sets["centre"] = {blk.id(0, cells_y)};
  for (std::size_t i = 0; i < m.elements.size(); ++i) m.element_sets["beam"].push_back(static_cast<int>(i + 1));
  return m;
}

Mesh hertz_mesh(double radius, double width, double height, double size_at_contact, int cells_x, int cells_y) {
  if (!(radius > width && width > 0 && height > 0))
    throw InputError(fmt::format("hertz_mesh: need 0 < width < radius (width {}, radius {})", width, radius));
  const auto xs = graded_points(width, size_at_contact, cells_x);
  const auto ys = graded_points(height, size_at_contact, cells_y);
  auto at = [](const std::vector<double>& t, double u) {  // linear between grid points (half steps)
    const int i = static_cast<int>(std::floor(u));
    if (i >= static_cast<int>(t.size()) - 1) return t.back();
    return t[i] + (u - i) * (t[i + 1] - t[i]);
  };
  Mesh m;
  const Block cyl = add_block(m, cells_x, cells_y, false, false, true, 0, [&](double u, double v) {
    const double x = at(xs, u), yc = radius - std::sqrt(radius * radius - x * x);
    return meshing::Node{x, yc + (height - yc) * at(ys, v) / height};
  });
  const int cyl_elements = static_cast<int>(m.elements.size());
  const Block blk = add_block(m, cells_x, cells_y, false, false, false, 1, [&](double u, double v) {
    return meshing::Node{at(xs, u), -at(ys, v)};
  });
  for (int i = 0; i <= cells_x; ++i) {
    m.node_sets["top"].push_back(cyl.id(2 * i, 2 * cells_y));
    m.node_sets["bottom"].push_back(blk.id(2 * i, 2 * cells_y));
  }
  for (int j = 0; j <= cells_y; ++j) {
    if (j < cells_y) m.node_sets["symmetry"].push_back(cyl.id(0, 2 * j));
    m.node_sets["symmetry"].push_back(blk.id(0, 2 * j));
  }
  // Contact edges: the cylinder's row j = 0 (edge 1-2 = S1); the block's row j = 0, whose mirrored
  // corner order puts the top edge between nodes 4 and 1 (S4).
  for (int i = 0; i < cells_x; ++i) {
    m.surfaces["cylinder"].push_back({i + 1, 1});
    m.surfaces["flat"].push_back({cyl_elements + i + 1, 4});
  }
  for (int i = 0; i < static_cast<int>(m.elements.size()); ++i)
    m.element_sets[i < cyl_elements ? "cylinder" : "block"].push_back(i + 1);
  return m;
}

}  // namespace gearval::fem
