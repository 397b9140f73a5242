#include "fem/condensed_contact.h"

#include <fmt/format.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>

#include "fem/ccx_deck.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/planar.h"
#include "util/numbers.h"

namespace gearval::fem {

// ---------------------------------------------------------------------------------------------
// QP: min 1/2 l'Al + g0'l, l >= 0, -a'l = T. The working set holds the bounds l_i = 0; the free
// set F the others. Each iteration solves the equality problem on F (KKT system with theta), and
// either steps to it (dropping a bound that blocks) or, at its solution, frees the constraint
// with the most negative gap (the bound's multiplier). Gaps are in metres: tolerances 1e-13 m
// (a thousandth of an atom) and 1e-9 of the torque-carrying force.
ContactQpResult solve_contact_qp(const Eigen::MatrixXd& A, const Eigen::VectorXd& g0, const Eigen::VectorXd& a,
                                 double torque) {
  const Eigen::Index m = g0.size();
  if (A.rows() != m || A.cols() != m || a.size() != m || !(torque > 0))
    throw std::invalid_argument("solve_contact_qp: inconsistent sizes or torque <= 0");
  Eigen::Index start = -1;
  for (Eigen::Index i = 0; i < m; ++i)
    if (a[i] < 0 && (start < 0 || g0[i] < g0[start])) start = i;
  if (start < 0) throw std::runtime_error("contact QP: no candidate constraint can carry the pinion torque");
  ContactQpResult r;
  r.force = Eigen::VectorXd::Zero(m);
  r.force[start] = -torque / a[start];
  std::vector<char> free(m, 0);
  free[start] = 1;
  const double gap_tol = 1e-13, force_tol = 1e-9 * r.force[start];
  const int max_iterations = 20 * static_cast<int>(m) + 100;
  for (r.iterations = 1; r.iterations <= max_iterations; ++r.iterations) {
    std::vector<Eigen::Index> F;
    for (Eigen::Index i = 0; i < m; ++i)
      if (free[i]) F.push_back(i);
    const Eigen::Index n = static_cast<Eigen::Index>(F.size());
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + 1, n + 1);
    Eigen::VectorXd rhs(n + 1);
    for (Eigen::Index p = 0; p < n; ++p) {
      for (Eigen::Index q = 0; q < n; ++q) K(p, q) = A(F[p], F[q]);
      K(p, n) = K(n, p) = a[F[p]];
      rhs[p] = -g0[F[p]];
    }
    rhs[n] = -torque;
    const Eigen::VectorXd x = K.partialPivLu().solve(rhs);
    if (!x.allFinite()) throw std::runtime_error("contact QP: singular equality system");
    // Step towards the equality solution; the first bound it would cross blocks.
    double alpha = 1;
    Eigen::Index block = -1;
    for (Eigen::Index p = 0; p < n; ++p) {
      const double l = r.force[F[p]], target = x[p];
      if (target < 0 && l - target > 0) {
        const double t = l / (l - target);
        if (t < alpha) alpha = t, block = F[p];
      }
    }
    for (Eigen::Index p = 0; p < n; ++p) r.force[F[p]] += alpha * (x[p] - r.force[F[p]]);
    r.rotation = x[n];
    if (block >= 0) {
      r.force[block] = 0;
      free[block] = 0;
      for (Eigen::Index p = 0; p < n; ++p)
        if (r.force[F[p]] <= force_tol) r.force[F[p]] = 0, free[F[p]] = 0;
      continue;
    }
    r.gap = A * r.force + g0 + r.rotation * a;
    Eigen::Index enter = -1;
    for (Eigen::Index i = 0; i < m; ++i)
      if (!free[i] && r.gap[i] < -gap_tol && (enter < 0 || r.gap[i] < r.gap[enter])) enter = i;
    if (enter < 0) {
      for (Eigen::Index i = 0; i < m; ++i)
        if (free[i]) r.gap[i] = 0;
      return r;
    }
    free[enter] = 1;
  }
  throw std::runtime_error(fmt::format("contact QP: no convergence in {} iterations", max_iterations));
}

// ---------------------------------------------------------------------------------------------
namespace {
// Calls fn(line_number, line) for every non-blank line of text (1-based numbers).
template <class Fn>
void for_each_line(const std::string& text, Fn fn) {
  std::size_t pos = 0, number = 0;
  while (pos < text.size()) {
    const std::size_t e = text.find('\n', pos);
    const std::string l = text.substr(pos, e == std::string::npos ? std::string::npos : e - pos);
    pos = e == std::string::npos ? text.size() : e + 1;
    ++number;
    if (l.find_first_not_of(" \t\r") != std::string::npos) fn(number, l);
  }
}
}  // namespace

namespace {
// The .sti lines, in pieces of whole lines (a few million lines: parsed in place, no line copies,
// no sscanf); the .dof rows folded first.
class StiffnessParser {
 public:
  StiffnessParser(const std::string& dof, const std::string& where, int layer_offset) : where_(where) {
    std::map<std::array<int, 2>, int> row_of;
    for_each_line(dof, [&](std::size_t line, const std::string& l) {
      int node = 0, d = 0;
      char tail = 0;
      if (std::sscanf(l.c_str(), " %d.%d %c", &node, &d, &tail) != 2 || node < 1 || d < 1 || d > 3)
        throw InputError(fmt::format("{}.dof line {}: expected 'node.dof', got '{}'", where, line, l));
      if (layer_offset > 0 && node > layer_offset) node -= layer_offset;
      const auto [it, fresh] = row_of.try_emplace({node, d}, static_cast<int>(s_.dofs.size()));
      if (fresh) s_.dofs.push_back({node, d});
      folded_.push_back(it->second);
    });
    n_ = static_cast<long>(folded_.size());
    if (n_ == 0) throw InputError(fmt::format("{}.dof: no degrees of freedom", where));
    diagonal_.assign(static_cast<std::size_t>(n_), 0);
  }
  // Whole lines in [p, end) (the last may lack its newline only at the end of the file).
  void lines(const char* p, const char* end) {
    while (p < end) {
      const char* eol = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      if (!eol) eol = end;
      ++line_;
      line(p, eol);
      p = eol + 1;
    }
  }
  StoredStiffness finish() {
    for (long k = 0; k < n_; ++k)
      if (!diagonal_[k])
        throw InputError(fmt::format("{}.sti: no diagonal entry for row {} (node {} dof {}): truncated?", where_, k + 1,
                                     s_.dofs[folded_[k]][0], s_.dofs[folded_[k]][1]));
    return std::move(s_);
  }

 private:
  static bool blank(char c) { return c == ' ' || c == '\t' || c == '\r'; }
  void line(const char* p, const char* eol) {
    const char* q = p;
    while (q < eol && blank(*q)) ++q;
    if (q == eol) return;
    char* a = nullptr;
    const long i = std::strtol(q, &a, 10);
    char* b = nullptr;
    const long j = a > q ? std::strtol(a, &b, 10) : 0;
    char* c = nullptr;
    const double v = b && b > a ? std::strtod(b, &c) : std::numeric_limits<double>::quiet_NaN();
    const char* r = c ? c : q;
    while (r < eol && blank(*r)) ++r;
    if (!c || c == b || r != eol || i < 1 || j < i || j > n_ || !std::isfinite(v))
      throw InputError(fmt::format("{}.sti line {}: expected 'row col value' with row <= col <= {}, got '{}'", where_,
                                   line_, n_, std::string(p, eol)));
    if (i == j) diagonal_[i - 1] = 1;
    const int fa = folded_[i - 1], fb = folded_[j - 1];
    // Folding two layers sums K over both ends: an entry between the twins of one dof counts twice.
    if (fa == fb) s_.upper.emplace_back(fa, fa, i == j ? v : 2 * v);
    else s_.upper.emplace_back(std::min(fa, fb), std::max(fa, fb), v);
  }

  std::string where_;
  StoredStiffness s_;
  std::vector<int> folded_;  // stored row -> row of s_
  std::vector<char> diagonal_;
  long n_ = 0;
  std::size_t line_ = 0;
};
}  // namespace

StoredStiffness parse_stored_stiffness(const std::string& sti, const std::string& dof, const std::string& where,
                                       int layer_offset) {
  StiffnessParser parser(dof, where, layer_offset);
  parser.lines(sti.data(), sti.data() + sti.size());
  return parser.finish();
}

StoredStiffness read_stored_stiffness(const std::filesystem::path& sti, const std::filesystem::path& dof,
                                      const std::string& where, int layer_offset) {
  StiffnessParser parser(read_file(dof), where, layer_offset);
  std::FILE* f = std::fopen(sti.c_str(), "rb");
  if (!f) throw ToolError(fmt::format("cannot open {}: {}", sti.string(), std::strerror(errno)));
  // 8 MB at a time: the file of a fine body runs to 100 MB.
  std::vector<char> buf(8u << 20);
  std::size_t kept = 0;
  for (;;) {
    const std::size_t got = std::fread(buf.data() + kept, 1, buf.size() - kept, f);
    const std::size_t have = kept + got;
    if (got == 0) {
      std::fclose(f);
      parser.lines(buf.data(), buf.data() + have);
      break;
    }
    const char* last = static_cast<const char*>(::memrchr(buf.data(), '\n', have));
    if (!last) {  // one line longer than the buffer: not a matrix file
      std::fclose(f);
      throw InputError(fmt::format("{}.sti: a line longer than {} bytes", where, buf.size()));
    }
    const std::size_t whole = static_cast<std::size_t>(last - buf.data()) + 1;
    try {
      parser.lines(buf.data(), buf.data() + whole);
    } catch (...) {
      std::fclose(f);
      throw;
    }
    kept = have - whole;
    std::memmove(buf.data(), buf.data() + whole, kept);
  }
  return parser.finish();
}

// ---------------------------------------------------------------------------------------------
namespace {

// True when the point (x, y) from the origin is certainly no nearer than `best` (so the nearest-
// segment searches skip std::hypot there): the squared length, rounded to within a few ulp, is
// compared with a margin, and only the undecided cases reach hypot.
inline bool no_nearer(double x, double y, double best) { return x * x + y * y > best * best * (1 + 1e-12); }

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Vec {
  double x = 0, y = 0;
};

// One node-to-segment constraint: slave node s against master point w_a x_a + w_b x_b with the
// master's outward normal n (pointing at the slave side).
struct Constraint {
  int pair = 0;
  int slave = 0, master_a = 0, master_b = 0;
  double wa = 1, wb = 0;
  Vec n;
  double g0 = 0;
  int slave_body = 0;
  bool at_vertex = false;  // the nearest master point is a vertex (normal: its pseudo-normal)
  // Mortar (segment-to-segment) row: the gap is the mean over the slave node's two edges, weighted
  // by its shape function, of the distance along each edge's normal to the master; `terms` is its
  // sensitivity to each body's nodal displacements (the node-to-segment fields above stay for the
  // diagnostics: the node's own projection).
  bool mortar = false;
  std::array<std::vector<std::pair<int, Vec>>, 2> terms;
};

// A gear's condensed view at its placement: its compliance block turned by the body's rigid
// rotation, and the displacement columns at its interest nodes for each constraint computed so far.
struct GearSystem {
  int body = 0;
  const CondensedBody* cb = nullptr;
  const meshing::Mesh* own_mesh = nullptr;
  int offset = 0;                         // request node id = body node id + offset
  double c = 1, s = 0;                    // rotation from the body's frame to the request's
  std::map<int, int> interest;            // request node -> index into X rows (2 per node)
  Eigen::MatrixXd X;                      // (2 * interest) x constraints: displacements [m/N]
  Vec to_body(Vec v) const { return {c * v.x + s * v.y, -s * v.x + c * v.y}; }
  Vec to_request(Vec v) const { return {c * v.x - s * v.y, s * v.x + c * v.y}; }
};

// The constraint's load pattern on one gear (the gap's sensitivity to that gear's nodal
// displacements): +n at the slave node, -w n at the master nodes.
std::vector<std::pair<int, Vec>> pattern(const Constraint& c, int body) {
  if (c.mortar) return c.terms[body];
  if (body == c.slave_body) return {{c.slave, c.n}};
  return {{c.master_a, {-c.wa * c.n.x, -c.wa * c.n.y}}, {c.master_b, {-c.wb * c.n.x, -c.wb * c.n.y}}};
}

}  // namespace

CondensedResult solve_condensed(const meshing::Mesh& mesh, const CondensedRequest& rq) {
  const auto t_start = Clock::now();
  if (rq.loads.empty() || rq.pairs.empty()) throw InputError(fmt::format("{}: nothing to solve", rq.name));
  CondensedResult res;
  auto X = [&](int id) { return Vec{mesh.nodes.at(id - 1).x, mesh.nodes.at(id - 1).y}; };
  auto rot = [&](int id) {  // body 0's rigid motion per unit amplitude at a node
    if (!rq.mode.rotation) return Vec{rq.mode.direction[0], rq.mode.direction[1]};
    const Vec p = X(id);
    return Vec{-(p.y - rq.mode.centre[1]), p.x - rq.mode.centre[0]};
  };
  auto sep = [&](int id) {  // initial separation beyond the mesh geometry [m]
    if (rq.separation.empty()) return 0.0;
    auto it = rq.separation.find(id);
    return it == rq.separation.end() ? 0.0 : it->second;
  };
  auto edge_of = [&](const meshing::Face& f) {
    const auto& e = mesh.elements.at(f.element - 1);
    const auto en = edge_nodes(e.type, f.face);
    if (en.mid >= 0) throw InputError(fmt::format("{}: condensed contact supports linear elements only", rq.name));
    return std::array<int, 2>{e.nodes[en.a], e.nodes[en.b]};
  };

  // 1. Potential constraints: every slave node of every pair, projected on its master polyline;
  //    and the reverse (master nodes on the slave polyline), which single-pass node-to-segment
  //    contact leaves free: their loaded gaps are reported as the master penetration.
  auto project = [&](const std::string& slave_surface, const std::string& master_surface, int pair, int slave_body) {
    std::vector<Constraint> out;
    std::vector<std::array<int, 2>> master;
    for (const auto& f : mesh.surfaces.at(master_surface)) master.push_back(edge_of(f));
    std::map<int, Vec> pseudo;  // master vertex -> sum of its edges' outward normals
    for (const auto& [a, b] : master) {
      const Vec A = X(a), B = X(b);
      const double L = planar_length(B.x - A.x, B.y - A.y);
      for (int v : {a, b}) pseudo[v].x += (B.y - A.y) / L, pseudo[v].y -= (B.x - A.x) / L;
    }
    std::set<int> slaves;
    for (const auto& f : mesh.surfaces.at(slave_surface))
      for (int v : edge_of(f)) slaves.insert(v);
    for (int s : slaves) {
      const Vec S = X(s);
      double best = std::numeric_limits<double>::infinity();
      Constraint c;
      c.pair = pair;
      c.slave = s;
      c.slave_body = slave_body;
      for (const auto& [a, b] : master) {
        const Vec A = X(a), B = X(b);
        const double dx = B.x - A.x, dy = B.y - A.y, L2 = dx * dx + dy * dy;
        const double t = std::clamp(((S.x - A.x) * dx + (S.y - A.y) * dy) / L2, 0.0, 1.0);
        const double qx = A.x + t * dx, qy = A.y + t * dy;
        if (no_nearer(S.x - qx, S.y - qy, best)) continue;
        const double d = planar_length(S.x - qx, S.y - qy);
        if (d >= best) continue;
        best = d;
        Vec n{dy, -dx};  // right of a->b: outward for counter-clockwise elements
        c.at_vertex = t == 0.0 || t == 1.0;
        if (c.at_vertex) n = pseudo[t == 0.0 ? a : b];
        const double ln = planar_length(n.x, n.y);
        c.n = {n.x / ln, n.y / ln};
        c.master_a = a, c.master_b = b, c.wa = 1 - t, c.wb = t;
        c.g0 = (S.x - qx) * c.n.x + (S.y - qy) * c.n.y + sep(s) + c.wa * sep(a) + c.wb * sep(b);
      }
      if (std::isfinite(best)) out.push_back(c);
    }
    return out;
  };
  // Convex corners of a surface (turning left by more than corner_angle between its edges, the
  // body on the left): a master corner would press into the slave flank between slave nodes
  // unconstrained, so corner nodes are constrained from both sides.
  auto convex_corners = [&](const std::string& surface) {
    std::map<int, Vec> in, out;  // vertex -> unit direction of the edge arriving / leaving
    for (const auto& f : mesh.surfaces.at(surface)) {
      const auto [a, b] = edge_of(f);
      const Vec A = X(a), B = X(b);
      const double L = planar_length(B.x - A.x, B.y - A.y);
      const Vec d{(B.x - A.x) / L, (B.y - A.y) / L};
      out[a] = d, in[b] = d;
    }
    std::set<int> corners;
    for (const auto& [v, d1] : in) {
      auto it = out.find(v);
      if (it == out.end()) continue;
      const Vec d2 = it->second;
      const double turn = std::atan2(d1.x * d2.y - d1.y * d2.x, d1.x * d2.x + d1.y * d2.y);
      if (turn > rq.corner_angle) corners.insert(v);
    }
    return corners;
  };
  // Mortar rows (rq.mortar) of pair p's slave nodes on the geometry pos(node, body): each slave
  // edge is cut where the master's vertices project onto it, and every piece is integrated by
  // 2-point Gauss (exact: shape function times a linear gap). A Gauss point's ray along its edge's
  // outward normal hits the nearest master edge that faces it within rq.mortar_facing_angle, in
  // front of it or behind it by less than the edge's length; a point without one adds nothing (a
  // tip face beside a loaded corner). The row is normalised by
  // the node's overlap length, so its multiplier is a force [N] and its gap a mean gap [m].
  const double facing_cos = std::cos(rq.mortar_facing_angle);
  auto cross = [](Vec a, Vec b) { return a.x * b.y - a.y * b.x; };
  auto apply_mortar = [&](std::vector<Constraint>& cs, std::size_t p, auto&& pos) {
    const auto& cp = rq.pairs[p];
    const int sb = cp.slave_body, mb = 1 - sb;
    struct Row {
      double overlap = 0;
      double separation = 0;  // integral of N times the points' separations [m^2]
      std::map<int, Vec> terms[2];
    };
    std::map<int, Row> rows;
    std::vector<std::array<int, 2>> master;
    std::vector<std::array<Vec, 2>> mx;
    for (const auto& f : mesh.surfaces.at(cp.master_surface)) {
      master.push_back(edge_of(f));
      mx.push_back({pos(master.back()[0], mb), pos(master.back()[1], mb)});
    }
    const double gauss = 1 / std::sqrt(3.0);
    for (const auto& f : mesh.surfaces.at(cp.slave_surface)) {
      const auto [a, b] = edge_of(f);
      const Vec A = pos(a, sb), B = pos(b, sb);
      const double L = planar_length(B.x - A.x, B.y - A.y);
      const Vec tau{(B.x - A.x) / L, (B.y - A.y) / L}, n{tau.y, -tau.x}, nu{-n.x, -n.y};
      // Cuts from the master vertices near the edge only (within 20 edge lengths of its line): a
      // farther master is far from contact, where the rows' inexact quadrature does not matter.
      std::vector<double> cuts{0.0, 1.0};
      for (const auto& e : mx)
        for (const Vec& V : e) {
          const double xi = ((V.x - A.x) * tau.x + (V.y - A.y) * tau.y) / L;
          if (xi > 0 && xi < 1 && std::abs((V.x - A.x) * n.x + (V.y - A.y) * n.y) < 20 * L) cuts.push_back(xi);
        }
      std::sort(cuts.begin(), cuts.end());
      for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const double x0 = cuts[k], x1 = cuts[k + 1];
        if (x1 - x0 < 1e-12) continue;
        for (double gp : {-gauss, gauss}) {
          const double xi = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * gp, w = 0.5 * (x1 - x0) * L;
          const Vec P{A.x + xi * (B.x - A.x), A.y + xi * (B.y - A.y)};
          double best = std::numeric_limits<double>::infinity(), hit_s = 0;
          std::size_t hit = 0;
          for (std::size_t j = 0; j < mx.size(); ++j) {
            const Vec C = mx[j][0], e{mx[j][1].x - C.x, mx[j][1].y - C.y};
            const double le = planar_length(e.x, e.y), den = cross(n, e);
            if (!(le > 0) || std::abs(den) < 1e-12 * le) continue;
            // Facing: the master edge's outward normal (e.y, -e.x)/le against the slave's.
            if (-(e.y * n.x - e.x * n.y) / le < facing_cos) continue;
            const Vec r{C.x - P.x, C.y - P.y};
            const double t = cross(r, e) / den, sj = cross(r, n) / den;
            // A master farther behind the point than its edge is long lies across the slave tooth (a
            // coast-side round's ray runs back through the tooth to the mating flank), not in contact.
            if (sj < 0 || sj > 1 || t < -L || std::abs(t) >= best) continue;
            best = std::abs(t), hit = j, hit_s = sj;
          }
          if (!std::isfinite(best)) continue;
          auto add = [&nu](Vec& v, double s) { v.x += s * nu.x, v.y += s * nu.y; };
          const int ma = master[hit][0], mb2 = master[hit][1];
          const double separation = (1 - xi) * sep(a) + xi * sep(b) + (1 - hit_s) * sep(ma) + hit_s * sep(mb2);
          for (const auto& [node, N] : {std::pair{a, 1 - xi}, std::pair{b, xi}}) {
            Row& row = rows[node];
            row.overlap += N * w;
            row.separation += N * w * separation;
            for (const auto& [k2, M] : {std::pair{a, 1 - xi}, std::pair{b, xi}}) add(row.terms[sb][k2], N * M * w);
            for (const auto& [k2, M] : {std::pair{master[hit][0], 1 - hit_s}, std::pair{master[hit][1], hit_s}})
              add(row.terms[mb][k2], -(N * M * w));
          }
        }
      }
    }
    for (Constraint& c : cs) {
      if (c.pair != static_cast<int>(p) || c.slave_body != sb) continue;
      auto it = rows.find(c.slave);
      c.mortar = it != rows.end() && it->second.overlap > 0;
      if (!c.mortar) continue;  // no master facing it: node-to-segment (far from contact)
      c.g0 = it->second.separation / it->second.overlap;
      for (int body = 0; body < 2; ++body) {
        c.terms[body].clear();
        for (const auto& [node, v] : it->second.terms[body]) {
          const Vec w{v.x / it->second.overlap, v.y / it->second.overlap};
          c.terms[body].push_back({node, w});
          c.g0 += w.x * X(node).x + w.y * X(node).y;  // the row on the undeformed coordinates
        }
      }
    }
  };
  std::vector<Constraint> potential, reverse;
  for (std::size_t p = 0; p < rq.pairs.size(); ++p) {
    const auto& cp = rq.pairs[p];
    auto fwd = project(cp.slave_surface, cp.master_surface, static_cast<int>(p), cp.slave_body);
    if (rq.mortar) apply_mortar(fwd, p, [&](int node, int) { return X(node); });
    const auto back = project(cp.master_surface, cp.slave_surface, static_cast<int>(p), 1 - cp.slave_body);
    const auto corners = convex_corners(cp.master_surface);
    potential.insert(potential.end(), fwd.begin(), fwd.end());
    for (const auto& c : back) (corners.count(c.slave) ? potential : reverse).push_back(c);
    res.corner_constraints += static_cast<int>(corners.size());
  }
  auto coupling = [&](const Constraint& c) {  // gap change per unit amplitude of body 0's rigid motion
    double v = 0;
    for (const auto& [node, w] : pattern(c, 0)) {
      const Vec r = rot(node);
      v += w.x * r.x + w.y * r.y;
    }
    return v;
  };
  const std::size_t np = potential.size();
  Eigen::VectorXd a_all(np);
  for (std::size_t i = 0; i < np; ++i) a_all[i] = coupling(potential[i]);

  // 2. Each gear's compliance: given (condensed once, placed rigidly), or condensed here on the
  //    request mesh onto every node of the contact surfaces.
  const auto& gear_name = rq.body_names;
  // The material, clamps and ccx settings of body g, as condense_body and its checks take them.
  auto body_condensation = [&](int g) {
    BodyCondensation bc;
    bc.name = fmt::format("{} ({}_matrix)", rq.name, gear_name[g]);
    bc.dir = rq.dir / (gear_name[g] + "_matrix");
    bc.plane = rq.plane;
    bc.thickness = rq.thickness;
    bc.youngs_modulus = rq.youngs_modulus;
    bc.poisson_ratio = rq.poisson_ratio;
    bc.body = g;
    bc.clamps = rq.clamps[g];
    bc.threads = rq.threads;
    bc.timeout_s = rq.timeout_s;
    bc.keep_heap = rq.keep_heap;
    return bc;
  };
  const bool given = rq.bodies[0].body && rq.bodies[1].body;
  if (!given && (rq.bodies[0].body || rq.bodies[1].body))
    throw InputError(fmt::format("{}: one condensed body given without the other", rq.name));
  CondensedBody own[2];
  GearSystem gear[2];
  for (int g = 0; g < 2; ++g) {
    GearSystem& G = gear[g];
    G.body = g;
    if (given) {
      const auto& pb = rq.bodies[g];
      G.cb = pb.body;
      G.own_mesh = pb.own_mesh;
      G.offset = pb.node_offset;
      G.c = std::cos(pb.angle), G.s = std::sin(pb.angle);
    } else {
      BodyCondensation bc = body_condensation(g);
      for (const auto& cp : rq.pairs)
        for (const auto* name : {&cp.slave_surface, &cp.master_surface})
          for (const auto& f : mesh.surfaces.at(*name))
            if (mesh.elements.at(f.element - 1).body == g)
              for (int v : edge_of(f)) bc.load_nodes.push_back(v);
      std::set<int> on_body;
      for (const auto& e : mesh.elements)
        if (e.body == g)
          for (int k = 0; k < meshing::node_count(e.type); ++k) on_body.insert(e.nodes[k]);
      for (int w : rq.watch_nodes)
        if (on_body.count(w)) bc.interest_nodes.push_back(w);
      bc.check = false;  // this path re-solves the position with ccx instead (ccx_recheck)
      own[g] = condense_body(mesh, bc);
      res.ccx_s += own[g].ccx_s;
      res.factor_s += own[g].factor_s;
      res.columns_s += own[g].condense_s;
      res.max_rss_kb = std::max(res.max_rss_kb, own[g].max_rss_kb);
      G.cb = &own[g];
      G.own_mesh = &mesh;
    }
    for (std::size_t i = 0; i < G.cb->interest_nodes.size(); ++i)
      G.interest[G.cb->interest_nodes[i] + G.offset] = static_cast<int>(i);
    G.X.resize(2 * static_cast<Eigen::Index>(G.interest.size()), 0);
    // Every node a constraint can touch must carry a condensed load.
    for (const auto* list : {&potential, &reverse})
      for (const auto& c : *list)
        for (const auto& [node, w] : pattern(c, g))
          if (G.cb->load_index(node - G.offset) < 0)
            throw InputError(fmt::format("{}: contact node {} of the {} has no condensed load (not on a contact "
                                         "surface of the condensed body)", rq.name, node, gear_name[g]));
  }
  for (int w : rq.watch_nodes)
    if (!gear[0].interest.count(w) && !gear[1].interest.count(w))
      throw InputError(fmt::format("{}: watch node {} is not among the condensed bodies' nodes of interest", rq.name, w));
  res.dofs_pinion = gear[0].cb->free_dofs;
  res.dofs_wheel = gear[1].cb->free_dofs;

  // Displacement columns for constraints [from, to) of `active`.
  std::vector<std::size_t> active;  // indices into potential, in the order of the X columns
  auto extend = [&](std::size_t from) {
    const auto t_columns = Clock::now();
    const Eigen::Index m = static_cast<Eigen::Index>(active.size()), add = m - static_cast<Eigen::Index>(from);
    for (auto& G : gear) {
      const Eigen::Index ni = static_cast<Eigen::Index>(G.interest.size());
      G.X.conservativeResize(Eigen::NoChange, m);
      Eigen::VectorXd col(2 * ni);
      for (Eigen::Index j = 0; j < add; ++j) {
        col.setZero();
        for (const auto& [node, w] : pattern(potential[active[from + j]], G.body)) {
          const Eigen::Index l = G.cb->load_index(node - G.offset);
          const Vec wb = G.to_body(w);
          col += wb.x * G.cb->compliance.col(2 * l) + wb.y * G.cb->compliance.col(2 * l + 1);
        }
        for (Eigen::Index k = 0; k < ni; ++k) {
          const Vec u = G.to_request({col[2 * k], col[2 * k + 1]});
          G.X(2 * k, from + j) = u.x, G.X(2 * k + 1, from + j) = u.y;
        }
      }
    }
    res.columns_s += since(t_columns);
  };
  // The constraint's gap change for displacement columns `u` (2 * interest per gear).
  auto gap_change = [&](const Constraint& c, const Eigen::VectorXd (&u)[2]) {
    double v = 0;
    for (const auto& G : gear)
      for (const auto& [node, w] : pattern(c, G.body)) {
        const int k = G.interest.at(node);
        v += w.x * u[G.body][2 * k] + w.y * u[G.body][2 * k + 1];
      }
    return v;
  };

  for (std::size_t i = 0; i < np; ++i)
    if (potential[i].g0 < rq.candidate_window) active.push_back(i);
  if (active.empty()) throw ToolError(fmt::format("{}: no slave node within {} m of its master", rq.name, rq.candidate_window));
  std::size_t computed = 0;
  std::vector<ContactQpResult> qp(rq.loads.size());
  std::map<std::string, std::vector<std::array<int, 2>>> edges_of_surface;
  for (const auto& cp : rq.pairs)
    for (const auto* name : {&cp.slave_surface, &cp.master_surface}) {
      auto& e = edges_of_surface[*name];
      if (e.empty())
        for (const auto& f : mesh.surfaces.at(*name)) e.push_back(edge_of(f));
    }
  for (res.sliding_iterations = 0;; ++res.sliding_iterations) {
  for (int round = 1;; ++round) {
    ++res.rounds;
    extend(computed);
    computed = active.size();
    const Eigen::Index m = static_cast<Eigen::Index>(computed);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(m, m);
    Eigen::VectorXd g0(m), a(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      g0[i] = potential[active[i]].g0;
      a[i] = a_all[active[i]];
      for (const auto& G : gear)
        for (const auto& [node, w] : pattern(potential[active[i]], G.body)) {
          const int k = G.interest.at(node);
          A.row(i) += w.x * G.X.row(2 * k) + w.y * G.X.row(2 * k + 1);
        }
    }
    A = 0.5 * (A + A.transpose()).eval();  // symmetric up to round-off
    std::set<std::size_t> in(active.begin(), active.end());
    std::vector<std::size_t> add;
    const auto t_qp = Clock::now();
    for (std::size_t t = 0; t < rq.loads.size(); ++t) {
      try {
        qp[t] = solve_contact_qp(A, g0, a, rq.loads[t]);
      } catch (const std::runtime_error& e) {
        throw ToolError(fmt::format("{}: {} at load {}", rq.name, e.what(), rq.loads[t]));
      }
      // Loaded gap of every slave node left out: one that would close joins the candidates.
      const Eigen::VectorXd u[2] = {gear[0].X * qp[t].force, gear[1].X * qp[t].force};
      for (std::size_t i = 0; i < np; ++i) {
        if (in.count(i)) continue;
        const double g = potential[i].g0 + gap_change(potential[i], u) + qp[t].rotation * a_all[i];
        if (g < 0.1 * rq.candidate_window) add.push_back(i), in.insert(i);
      }
    }
    res.qp_s += since(t_qp);
    if (add.empty()) break;
    if (round == 6)
      throw ToolError(fmt::format("{}: the contact candidates still grew after {} rounds ({} of {} slave nodes)",
                                  rq.name, round, active.size(), np));
    active.insert(active.end(), add.begin(), add.end());
  }
  if (!rq.finite_sliding) break;
  // Finite sliding: re-project every constraint on the geometry deformed at the middle load (the
  // slave node's nearest point on the deformed master polyline, that segment's deformed normal),
  // keep it linear in u about that projection, and solve again until no contact point moves.
  {
    const std::size_t t = rq.loads.size() / 2;
    // Every constraint searches the whole other surface: each node's deformed position and each
    // surface's vertex pseudo-normals are computed once per pass.
    std::map<int, Vec> deformed[2];
    auto position = [&](int node, int body) {
      if (auto it = deformed[body].find(node); it != deformed[body].end()) return it->second;
      const GearSystem& G = gear[body];
      const int k = G.interest.at(node);
      Vec p = X(node);
      p.x += G.X.row(2 * k).dot(qp[t].force), p.y += G.X.row(2 * k + 1).dot(qp[t].force);
      if (body == 0) {
        const Vec r = rot(node);
        p.x += qp[t].rotation * r.x, p.y += qp[t].rotation * r.y;
      }
      deformed[body].emplace(node, p);
      return p;
    };
    std::map<const std::vector<std::array<int, 2>>*, std::map<int, Vec>> pseudo_of;
    std::vector<double> in_contact(np, 0.0);
    for (std::size_t j = 0; j < active.size(); ++j) in_contact[active[j]] = qp[t].force[static_cast<Eigen::Index>(j)];
    double shift = 0;  // largest move of a contact's master point (undeformed coordinates) [m]
    std::vector<Constraint> updated = potential;
    for (std::size_t i = 0; i < np; ++i) {
      Constraint& c = updated[i];
      const auto& cp = rq.pairs[c.pair];
      const int mb = 1 - c.slave_body;
      const auto& edges = edges_of_surface.at(c.slave_body == cp.slave_body ? cp.master_surface : cp.slave_surface);
      std::map<int, Vec>& pseudo = pseudo_of[&edges];
      if (pseudo.empty())
        for (const auto& [a, b] : edges) {
          const Vec A = position(a, mb), B = position(b, mb);
          const double L = planar_length(B.x - A.x, B.y - A.y);
          for (int v : {a, b}) pseudo[v].x += (B.y - A.y) / L, pseudo[v].y -= (B.x - A.x) / L;
        }
      const Vec S = position(c.slave, c.slave_body);
      double best = std::numeric_limits<double>::infinity();
      for (const auto& [a, b] : edges) {
        const Vec A = position(a, mb), B = position(b, mb);
        const double dx = B.x - A.x, dy = B.y - A.y, L2 = dx * dx + dy * dy;
        const double tt = std::clamp(((S.x - A.x) * dx + (S.y - A.y) * dy) / L2, 0.0, 1.0);
        if (no_nearer(S.x - (A.x + tt * dx), S.y - (A.y + tt * dy), best)) continue;
        const double d = planar_length(S.x - (A.x + tt * dx), S.y - (A.y + tt * dy));
        if (d >= best) continue;
        best = d;
        Vec n{dy, -dx};
        c.at_vertex = tt == 0.0 || tt == 1.0;
        if (c.at_vertex) n = pseudo[tt == 0.0 ? a : b];
        const double ln = planar_length(n.x, n.y);
        c.n = {n.x / ln, n.y / ln};
        c.master_a = a, c.master_b = b, c.wa = 1 - tt, c.wb = tt;
      }
      const Vec S0 = X(c.slave), A0 = X(c.master_a), B0 = X(c.master_b);
      c.g0 = (S0.x - c.wa * A0.x - c.wb * B0.x) * c.n.x + (S0.y - c.wa * A0.y - c.wb * B0.y) * c.n.y + sep(c.slave) +
             c.wa * sep(c.master_a) + c.wb * sep(c.master_b);
      if (in_contact[i] > 0) {
        const Constraint& o = potential[i];
        const Vec P{o.wa * X(o.master_a).x + o.wb * X(o.master_b).x, o.wa * X(o.master_a).y + o.wb * X(o.master_b).y};
        const Vec Q{c.wa * A0.x + c.wb * B0.x, c.wa * A0.y + c.wb * B0.y};
        shift = std::max(shift, planar_length(Q.x - P.x, Q.y - P.y));
      }
    }
    if (rq.mortar) {
      // The mortar rows on the deformed geometry; a row's move: its master centroid (undeformed
      // coordinates, weighted by the master terms' magnitudes).
      for (std::size_t p = 0; p < rq.pairs.size(); ++p) apply_mortar(updated, p, position);
      auto centroid = [&](const Constraint& c) {
        Vec q;
        double sum = 0;
        for (const auto& [node, w] : c.terms[1 - c.slave_body]) {
          const double m = planar_length(w.x, w.y);
          q.x += m * X(node).x, q.y += m * X(node).y, sum += m;
        }
        return Vec{q.x / sum, q.y / sum};
      };
      for (std::size_t i = 0; i < np; ++i)
        if (in_contact[i] > 0 && potential[i].mortar && updated[i].mortar) {
          const Vec P = centroid(potential[i]), Q = centroid(updated[i]);
          shift = std::max(shift, planar_length(Q.x - P.x, Q.y - P.y));
        }
    }
    res.sliding_shift = shift;
    if (shift < rq.sliding_tolerance) break;
    if (res.sliding_iterations == 8) {
      res.warnings.push_back(fmt::format("condensed contact: re-projection still moved a contact point by {:.2e} m after "
                                         "{} passes", shift, res.sliding_iterations));
      break;
    }
    potential = std::move(updated);
    for (std::size_t i = 0; i < np; ++i) a_all[i] = coupling(potential[i]);
    for (auto& G : gear) G.X.resize(G.X.rows(), 0);
    computed = 0;
  }
  }
  res.candidates = static_cast<int>(active.size());

  // 3. States at each load.
  for (std::size_t t = 0; t < rq.loads.size(); ++t) {
    res.qp_iterations += qp[t].iterations;
    CondensedState st;
    st.load = rq.loads[t];
    st.amplitude = qp[t].rotation;
    st.pair_force.assign(rq.pairs.size(), 0.0);
    for (std::size_t j = 0; j < active.size(); ++j) {
      const double l = qp[t].force[static_cast<Eigen::Index>(j)];
      st.pair_force[potential[active[j]].pair] += l;
      if (l > 0) ++st.active;
      st.force.push_back(l);
      const Vec p = X(potential[active[j]].slave);
      st.position.push_back({p.x, p.y});
    }
    {
      const Eigen::VectorXd u[2] = {gear[0].X * qp[t].force, gear[1].X * qp[t].force};
      st.master_gap = std::numeric_limits<double>::infinity();
      // Over master nodes facing a slave edge: beside a slave corner the nearest slave point is
      // the corner itself, and a gap along its pseudo-normal means nothing.
      for (const auto& c : reverse) {
        if (c.at_vertex) continue;
        const double g = c.g0 + gap_change(c, u) + qp[t].rotation * coupling(c);
        if (g < st.master_gap) st.master_gap = g, st.master_gap_node = c.slave, st.master_gap_g0 = c.g0;
      }
    }
    for (int w : rq.watch_nodes)
      for (const auto& G : gear) {
        auto it = G.interest.find(w);
        if (it == G.interest.end()) continue;
        std::array<double, 2> u{G.X.row(2 * it->second).dot(qp[t].force), G.X.row(2 * it->second + 1).dot(qp[t].force)};
        if (G.body == 0) {
          const Vec r = rot(w);
          u[0] += st.amplitude * r.x, u[1] += st.amplitude * r.y;
        }
        st.displacement[w] = u;
      }
    res.states.push_back(std::move(st));
  }
  // Small-sliding check at the middle load: every constraint in contact, re-measured exactly on
  // the deformed geometry (slave node against the deformed master polyline). The linearised gap
  // is 0 there; the exact one shows what freezing the projection costs (e.g. sliding over a
  // master vertex whose edges turn).
  {
    const std::size_t t = rq.loads.size() / 2;
    std::map<int, Vec> displaced[2];  // once per node: every check searches a whole surface
    auto disp = [&](int node, int body) {
      if (auto it = displaced[body].find(node); it != displaced[body].end()) return it->second;
      const GearSystem& G = gear[body];
      const int k = G.interest.at(node);
      Vec u{G.X.row(2 * k).dot(qp[t].force), G.X.row(2 * k + 1).dot(qp[t].force)};
      if (body == 0) {
        const Vec r = rot(node);
        u.x += qp[t].rotation * r.x, u.y += qp[t].rotation * r.y;
      }
      displaced[body].emplace(node, u);
      return u;
    };
    // Signed distance of node `node` (on body `body`) to the deformed polyline `surface` of the
    // other body (> 0 outside it), and how far its nearest point lies from `Q0` in undeformed
    // coordinates.
    auto exact_gap = [&](int node, int body, const std::string& surface, Vec Q0) {
      const int mb = 1 - body;
      const Vec us = disp(node, body), S0 = X(node);
      const Vec S{S0.x + us.x, S0.y + us.y};
      double best = std::numeric_limits<double>::infinity(), gap = 0, slide = 0;
      for (const auto& f : mesh.surfaces.at(surface)) {
        const auto [a, b] = edge_of(f);
        const Vec ua = disp(a, mb), ub = disp(b, mb), A0 = X(a), B0 = X(b);
        const Vec A{A0.x + ua.x, A0.y + ua.y}, B{B0.x + ub.x, B0.y + ub.y};
        const double dx = B.x - A.x, dy = B.y - A.y, L2 = dx * dx + dy * dy;
        const double tt = std::clamp(((S.x - A.x) * dx + (S.y - A.y) * dy) / L2, 0.0, 1.0);
        const double qx = A.x + tt * dx, qy = A.y + tt * dy;
        if (no_nearer(S.x - qx, S.y - qy, best)) continue;
        const double d = planar_length(S.x - qx, S.y - qy);
        if (d >= best) continue;
        best = d;
        const double L = std::sqrt(L2);
        gap = ((S.x - qx) * dy - (S.y - qy) * dx) / L + sep(node) + (1 - tt) * sep(a) + tt * sep(b);  // > 0 outside
        slide = planar_length(A0.x + tt * (B0.x - A0.x) - Q0.x, A0.y + tt * (B0.y - A0.y) - Q0.y);
      }
      return std::pair{gap, slide};
    };
    auto other_surface = [&](const Constraint& c) -> const std::string& {
      const auto& cp = rq.pairs[c.pair];
      return c.slave_body == cp.slave_body ? cp.master_surface : cp.slave_surface;
    };
    for (std::size_t j = 0; j < active.size(); ++j) {
      if (!(qp[t].force[static_cast<Eigen::Index>(j)] > 0)) continue;
      const Constraint& c = potential[active[j]];
      const Vec Q0{c.wa * X(c.master_a).x + c.wb * X(c.master_b).x, c.wa * X(c.master_a).y + c.wb * X(c.master_b).y};
      const auto [gap, slide] = exact_gap(c.slave, c.slave_body, other_surface(c), Q0);
      if (std::abs(gap) > std::abs(res.sliding_gap)) res.sliding_gap = gap;
      res.sliding = std::max(res.sliding, slide);
    }
    // Single-pass node-to-segment leaves the master's nodes (all but its convex corners) free to
    // cross the slave surface; measured exactly on the deformed geometry, this is what they do.
    res.master_penetration_node = 0;
    for (const auto& c : reverse) {
      const double gap = exact_gap(c.slave, c.slave_body, other_surface(c), X(c.slave)).first;
      if (gap < res.master_penetration) res.master_penetration = gap, res.master_penetration_node = c.slave;
    }
    // 0.5 um is ~1.5 % of the mesh approach at the case load (~35 um), far above the 0.1 um seen on
    // smooth flanks; measured +1.6 um where chen2021's undercut lip bears (fem/README.md).
    if (std::abs(res.sliding_gap) > 0.5e-6)
      res.warnings.push_back(fmt::format(
          "condensed contact: a contact held closed is {:+.2f} um apart on the deformed geometry (contact points "
          "slid up to {:.1f} um; the small-sliding linearisation is strained here)",
          res.sliding_gap * 1e6, res.sliding * 1e6));
    if (res.master_penetration < -0.5e-6)
      res.warnings.push_back(fmt::format(
          "condensed contact: master node {} lies {:.2f} um inside the slave surface on the deformed geometry ({})",
          res.master_penetration_node, -res.master_penetration * 1e6,
          rq.finite_sliding ? "a master corner turning less than fem.condensed_corner_angle_deg?"
                            : "the small-sliding linearisation, or a master corner turning less than "
                              "fem.condensed_corner_angle_deg"));
  }

  // 4. Wheel-bore reactions at the middle torque, R = K_cf K_ff^-1 f - f_c; with rq.ccx_recheck
  //    ccx re-solves each gear (on its own mesh, in its own frame) under the same nodal forces, and
  //    its displacements and reactions must agree (a check of the whole matrix path: reading, dof
  //    map, clamping, factorisation, condensation, placement).
  const std::size_t mid = rq.loads.size() / 2;
  double du = 0, umax = 0, dr = 0, rmax = 0;
  for (const auto& G : gear) {
    std::map<int, Vec> f;  // body node id -> load in the body's frame [N]
    for (std::size_t j = 0; j < active.size(); ++j)
      for (const auto& [node, w] : pattern(potential[active[j]], G.body)) {
        const double l = qp[mid].force[static_cast<Eigen::Index>(j)];
        const Vec wb = G.to_body(w);
        f[node - G.offset].x += l * wb.x, f[node - G.offset].y += l * wb.y;
      }
    const CondensedBody& cb = *G.cb;
    Eigen::VectorXd load = Eigen::VectorXd::Zero(cb.compliance.cols());
    for (const auto& [node, v] : f) {
      const Eigen::Index l = cb.load_index(node);
      load[2 * l] += v.x, load[2 * l + 1] += v.y;
    }
    // Support force R_c = K_cf u_f - f_c (a load on a clamped dof goes straight into the support).
    const Eigen::VectorXd internal = cb.support * load;
    std::map<int, Vec> R;  // request node -> reaction in the request frame [N]
    {
      std::map<int, Vec> local;
      for (std::size_t k = 0; k < cb.support_dofs.size(); ++k) {
        const auto [node, d] = cb.support_dofs[k];
        double r = internal[static_cast<Eigen::Index>(k)];
        auto it = f.find(node);
        if (it != f.end()) r -= d == 1 ? it->second.x : it->second.y;
        (d == 1 ? local[node].x : local[node].y) = r;
      }
      for (const auto& [node, v] : local) R[node + G.offset] = G.to_request(v);
    }
    if (G.body == 1)
      for (const auto& [node, v] : R) res.support_ids.push_back(node), res.support_forces.push_back({v.x, v.y});
    if (!rq.ccx_recheck) continue;
    std::map<int, std::array<double, 2>> loads;
    for (const auto& [node, v] : f) loads[node] = {v.x, v.y};
    const std::string check = gear_name[G.body] + "_check";
    const CcxAgreement agreement =
        ccx_agreement(*G.own_mesh, body_condensation(G.body), cb, loads, rq.name + " (" + check + ")", rq.dir / check);
    res.ccx_s += agreement.wall_s;
    res.max_rss_kb = std::max(res.max_rss_kb, agreement.max_rss_kb);
    du = std::max(du, agreement.displacement_diff), umax = std::max(umax, agreement.displacement_max);
    dr = std::max(dr, agreement.support_diff), rmax = std::max(rmax, agreement.support_max);
  }
  res.recheck_displacement = umax > 0 ? du / umax : 0;
  res.recheck_reaction = rmax > 0 ? dr / rmax : 0;
  // ccx prints 7 significant digits; a broken dof map or clamp is off by O(1).
  if (rq.ccx_recheck && !(res.recheck_displacement < 1e-5 && res.recheck_reaction < 1e-4))
    throw ToolError(fmt::format("{}: ccx's re-solve under the contact forces differs from the condensed solution by "
                                "{:.2e} of the largest displacement and {:.2e} of the largest bore reaction (matrix "
                                "path broken; logs in {})",
                                rq.name, res.recheck_displacement, res.recheck_reaction, rq.dir.string()));
  res.wall_s = since(t_start);
  std::string log = fmt::format("# condensed contact solve: {}\n", rq.name);
  log += fmt::format("free dofs: {} {}, {} {}\n", gear_name[0], res.dofs_pinion, gear_name[1], res.dofs_wheel);
  log += rq.mortar ? fmt::format("slave rows: mortar (Gauss points facing the master within {:.0f} deg)\n",
                                 rq.mortar_facing_angle * 180 / pi)
                   : std::string("slave rows: node-to-segment\n");
  log += fmt::format("slave nodes {} (of them master-side corners {}), candidates {} after {} round(s), first "
                     "window {} m\n",
                     np, res.corner_constraints, res.candidates, res.rounds, rq.candidate_window);
  for (const auto& st : res.states)
    log += fmt::format("load {}: amplitude {:.9e}, {} constraints in contact, pair forces {} N, smallest master "
                       "node gap {:.3e} m (linearised about the unloaded projection; node {}, unloaded {:.3e} m)\n",
                       st.load, st.amplitude, st.active, fmt::join(st.pair_force, " / "), st.master_gap,
                       st.master_gap_node, st.master_gap_g0);
  log += fmt::format("QP iterations {}\n", res.qp_iterations);
  {  // where the middle load is carried: a concentrated contact shows as one constraint with most of it
    const CondensedState& st = res.states[res.states.size() / 2];
    log += "contacts at the middle load (slave node of the constraint, x y [m], force [N]):";
    for (std::size_t j = 0; j < st.force.size(); ++j)
      if (st.force[j] > 0)
        log += fmt::format(" {} ({:.6e} {:.6e}) {:.2f};", potential[active[j]].slave, st.position[j][0],
                           st.position[j][1], st.force[j]);
    log += "\n";
  }
  if (rq.finite_sliding)
    log += fmt::format("finite sliding: {} re-projection pass(es), the last moved a contact point by {:.3e} m\n",
                       res.sliding_iterations, res.sliding_shift);
  log += fmt::format("small sliding at the middle load: contact points slid up to {:.3e} m along the master; exact "
                     "gap of the contacts on the deformed geometry up to {:+.3e} m (0 in the linearised solve)\n",
                     res.sliding, res.sliding_gap);
  log += fmt::format("master nodes at the middle load, exactly on the deformed geometry: smallest gap to the slave "
                     "surface {:+.3e} m (node {})\n",
                     res.master_penetration, res.master_penetration_node);
  if (rq.ccx_recheck)
    log += fmt::format("ccx re-solve vs condensed: displacements {:.3e} of the largest, bore reactions {:.3e}\n",
                       res.recheck_displacement, res.recheck_reaction);
  else
    log += "ccx re-solve: not requested for this position\n";
  log += fmt::format("time [s]: total {:.2f}, ccx {:.2f}, factorisation {:.2f}, columns {:.2f}, QP {:.2f}\n",
                     res.wall_s, res.ccx_s, res.factor_s, res.columns_s, res.qp_s);
  for (const auto& w : res.warnings) log += w + "\n";
  write_file_atomic(rq.dir / "condensed.txt", log);
  return res;
}

}  // namespace gearval::fem
