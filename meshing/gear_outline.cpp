#include "meshing/gear_outline.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "util/error.h"
#include "util/numbers.h"

namespace gearval::meshing {

namespace {

Point2 mirror(const Point2& p) { return {p[0], -p[1]}; }

// C1 ramp from 0 (t = 0, zero slope) to value v with slope dv (per unit t) at t = 1.
double ramp(double t, double v, double dv) {
  const double t2 = t * t, t3 = t2 * t;
  return std::max(0.0, v * (3 * t2 - 2 * t3) + dv * (t3 - t2));
}

// The drive-side root curve (fillet or straight root, tooth frame) below a worn flank that
// ends at depth h0 > 0 on the junction with it: offset inwards by a depth that falls C1 from h0
// (slope dh_ds per metre of flank towards the tip) to zero over `length` of arc. The offset
// direction turns from the flank's normal n0 at the junction to the curve's own, so the two
// worn curves share the junction point. p0 is the junction's parameter, p1 the far end's.
std::function<Point2(double)> worn_root_curve(std::function<Point2(double)> root, double p0,
                                              double p1, const Point2& n0, double h0,
                                              double dh_ds, double length) {
  const double dp = 1e-7 * std::abs(p1 - p0);
  auto normal = [root, dp](double p) {  // unit, sign fixed below
    const Point2 a = root(p - dp), b = root(p + dp);
    const double l = std::hypot(b[0] - a[0], b[1] - a[1]);
    return Point2{(b[1] - a[1]) / l, (a[0] - b[0]) / l};
  };
  const Point2 m0 = normal(p0);
  const double sign = m0[0] * n0[0] + m0[1] * n0[1] > 0 ? 1.0 : -1.0;
  // Arc length from the junction as summed chords (2000 steps over the curve), until past `length`.
  std::vector<double> ps{p0}, ss{0.0};
  const int n = 2000;
  for (int i = 1; i <= n && ss.back() <= length; ++i) {
    const double p = p0 + (p1 - p0) * i / n;
    const Point2 a = root(ps.back()), b = root(p);
    ss.push_back(ss.back() + std::hypot(b[0] - a[0], b[1] - a[1]));
    ps.push_back(p);
  }
  if (ss.back() <= length) length = 0.5 * ss.back();  // a short root curve: taper over half
  return [=](double p) {
    const Point2 x = root(p);
    const double u = (p - p0) / (p1 - p0);  // 0 at the junction, 1 at the far end
    if (u >= (ps.back() - p0) / (p1 - p0)) return x;
    const double t = std::max(0.0, u) * n;
    const auto i = std::min(static_cast<std::size_t>(t), ps.size() - 2);
    const double s = ss[i] + (ss[i + 1] - ss[i]) * (t - static_cast<double>(i));
    if (s >= length) return x;
    const double h = ramp(1 - s / length, h0, dh_ds * length), w = s / length;
    const Point2 m = normal(p);
    double nx = (1 - w) * n0[0] + w * sign * m[0], ny = (1 - w) * n0[1] + w * sign * m[1];
    const double l = std::hypot(nx, ny);
    return Point2{x[0] - h * nx / l, x[1] - h * ny / l};
  };
}

// Adds samples of c.exact between c's samples until every chord's midpoint lies within tol of
// the curve: the mesh's boundary nodes are moved onto the exact curve, and a spline through too
// few samples of a worn root's taper (a dip of some um over 0.1 mm) put them past their
// neighbours at the corner size (inverted elements).
void resolve_samples(OutlineCurve& c, double tol) {
  std::vector<double> params{c.params.front()};
  std::vector<Point2> points{c.points.front()};
  const std::function<void(double, const Point2&, double, const Point2&, int)> add =
      [&](double pa, const Point2& a, double pb, const Point2& b, int depth) {
        const double pm = 0.5 * (pa + pb);
        const Point2 m = c.exact(pm);
        if (depth < 12 && std::hypot(m[0] - 0.5 * (a[0] + b[0]), m[1] - 0.5 * (a[1] + b[1])) > tol) {
          add(pa, a, pm, m, depth + 1);
          add(pm, m, pb, b, depth + 1);
          return;
        }
        params.push_back(pb);
        points.push_back(b);
      };
  for (std::size_t i = 0; i + 1 < c.points.size(); ++i) add(c.params[i], c.points[i], c.params[i + 1], c.points[i + 1], 0);
  c.params = std::move(params);
  c.points = std::move(points);
}

}  // namespace

// Splits a root curve where it crosses `radius` about `centre`: the piece outside (towards the
// involute start) is meshed at the corner size and goes into `out` first if it comes first; `c`
// keeps the rest. Nothing happens if the curve does not cross it between its samples.
void split_at_radius(OutlineCurve& c, const Point2& centre, double radius, std::vector<OutlineCurve>& out) {
  const std::size_t n = c.points.size();
  if (n < 3) return;
  auto outside = [&](std::size_t i) { return std::hypot(c.points[i][0] - centre[0], c.points[i][1] - centre[1]) >= radius; };
  std::size_t k = 0;  // the shared sample
  bool front = false;
  if (outside(0) && !outside(n - 1)) {
    while (k + 1 < n && outside(k + 1)) ++k;
    ++k;
    front = true;
  } else if (outside(n - 1) && !outside(0)) {
    k = n - 1;
    while (k > 0 && outside(k - 1)) --k;
    --k;
  } else {
    if (outside(0)) c.corner_refine = true;  // wholly outside
    return;
  }
  if (k == 0 || k + 1 >= n) {
    c.corner_refine = true;
    return;
  }
  OutlineCurve a = c, b = c;
  a.points.assign(c.points.begin(), c.points.begin() + static_cast<long>(k) + 1);
  a.params.assign(c.params.begin(), c.params.begin() + static_cast<long>(k) + 1);
  b.points.assign(c.points.begin() + static_cast<long>(k), c.points.end());
  b.params.assign(c.params.begin() + static_cast<long>(k), c.params.end());
  (front ? a : b).corner_refine = true;
  out.push_back(std::move(a));
  c = std::move(b);
}

double root_wear_depth(const FlankWearProfile& wear, const analytic::ToothProfile& tp, double s) {
  if (wear.empty() || s < 0) return 0;
  const double xi_lo = tp.involute_roll_min(), h0 = wear.depth(xi_lo), length = wear.taper_length();
  if (!(h0 > 0) || s >= length) return 0;
  const double rb = tp.gear().base_radius, dxi = 1e-6;
  const double ds = 0.5 * rb * ((xi_lo + dxi) * (xi_lo + dxi) - xi_lo * xi_lo);
  const double dh_ds = (wear.depth(xi_lo + dxi) - h0) / ds;
  return ramp(1 - s / length, h0, dh_ds * length);
}

namespace {

// Samples of the involute between two rolls at uniform arc length of the healthy involute
// (s = r_b xi^2 / 2), from `from` to `to` (either direction), end points exact.
std::vector<double> involute_rolls(double from, double to, double rb, double spacing) {
  const double s0 = 0.5 * rb * from * from, s1 = 0.5 * rb * to * to;
  const int n = std::max(4, static_cast<int>(std::ceil(std::abs(s1 - s0) / spacing)) + 1);
  std::vector<double> r(n);
  for (int i = 0; i < n; ++i) {
    const double s = s0 + (s1 - s0) * i / (n - 1);
    r[i] = i == 0 ? from : i == n - 1 ? to : std::sqrt(2 * s / rb);
  }
  return r;
}

struct Chain {
  std::vector<OutlineCurve> curves;
  void add(OutlineCurve c) { curves.push_back(std::move(c)); }
};

OutlineCurve arc_curve(CurveRole role, int tooth, bool fine, const Point2& centre, double radius,
                       double a0, double a1, double spacing) {
  OutlineCurve c;
  c.role = role;
  c.tooth = tooth;
  c.fine = fine;
  c.circle = true;
  c.exact = [centre, radius](double a) {
    return Point2{centre[0] + radius * std::cos(a), centre[1] + radius * std::sin(a)};
  };
  const int n = std::max(3, static_cast<int>(std::ceil(radius * std::abs(a1 - a0) / spacing)) + 1);
  for (int i = 0; i < n; ++i) {
    const double a = a0 + (a1 - a0) * i / (n - 1);
    c.params.push_back(a);
    c.points.push_back(c.exact(a));
  }
  return c;
}

// Splits an arc into pieces of at most max_angle (Gmsh circle arcs must stay below pi).
void add_arcs(std::vector<OutlineCurve>& out, CurveRole role, int tooth, bool fine,
              const Point2& centre, double radius, double a0, double a1, double spacing,
              double max_angle = pi / 3) {
  const int pieces = std::max(1, static_cast<int>(std::ceil(std::abs(a1 - a0) / max_angle)));
  for (int i = 0; i < pieces; ++i)
    out.push_back(arc_curve(role, tooth, fine, centre, radius, a0 + (a1 - a0) * i / pieces,
                            a0 + (a1 - a0) * (i + 1) / pieces, spacing));
}

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

double cross(const Point2& a, const Point2& b, const Point2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

bool segments_cross(const Point2& p1, const Point2& p2, const Point2& q1, const Point2& q2) {
  const double d1 = cross(q1, q2, p1), d2 = cross(q1, q2, p2);
  const double d3 = cross(p1, p2, q1), d4 = cross(p1, p2, q2);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  // Collinear overlaps count as crossings too (a fold back onto itself).
  auto on = [](const Point2& a, const Point2& b, const Point2& p, double d) {
    return d == 0 && std::min(a[0], b[0]) <= p[0] && p[0] <= std::max(a[0], b[0]) &&
           std::min(a[1], b[1]) <= p[1] && p[1] <= std::max(a[1], b[1]);
  };
  return on(q1, q2, p1, d1) || on(q1, q2, p2, d2) || on(p1, p2, q1, d3) || on(p1, p2, q2, d4);
}
}  // namespace

const char* role_name(CurveRole r) {
  switch (r) {
    case CurveRole::drive_flank: return "drive_flank";
    case CurveRole::coast_flank: return "coast_flank";
    case CurveRole::fillet: return "fillet";
    case CurveRole::straight_root: return "straight_root";
    case CurveRole::tip: return "tip";
    case CurveRole::root: return "root";
    case CurveRole::bore: return "bore";
  }
  return "?";
}

Point2 worn_flank_point(const analytic::ToothProfile& tp, const FlankWearProfile* wear, double xi) {
  const Point2 x = tp.involute(xi);
  // Beyond the tip roll the depth is held, so a worn flank can be extended to the tip circle.
  const double h = wear ? wear->depth(std::min(xi, tp.tip_roll())) : 0.0;
  if (h == 0.0) return x;
  const Point2 n = tp.involute_normal(xi);
  return {x[0] - h * n[0], x[1] - h * n[1]};
}

Point2 place(const Point2& p, double angle, const Point2& centre) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {centre[0] + c * p[0] - s * p[1], centre[1] + s * p[0] + c * p[1]};
}

FlankWearProfile::FlankWearProfile(const analytic::WearProfile* wear, double roll_lo,
                                   double roll_hi, double rb, double taper_length)
    : wear_(wear), taper_length_(taper_length) {
  if (empty()) return;
  xi0_ = wear_->roll().front();
  xi1_ = wear_->roll().back();
  h0_ = wear_->depth(xi0_);
  h1_ = wear_->depth(xi1_);
  // Arc length s = r_b xi^2 / 2. Where the involute leaves less than a quarter of the taper
  // length beyond the table, the end depth is held to the end of the involute instead (a ramp
  // squeezed into a few um would be a step).
  auto room = [rb](double x0, double x1) { return 0.5 * rb * std::abs(x1 * x1 - x0 * x0); };
  hold_lo_ = xi0_ > roll_lo && room(roll_lo, xi0_) < 0.25 * taper_length;
  hold_hi_ = xi1_ < roll_hi && room(xi1_, roll_hi) < 0.25 * taper_length;
  taper_lo_ = std::max(roll_lo, std::sqrt(std::max(0.0, xi0_ * xi0_ - 2 * taper_length / rb)));
  taper_hi_ = std::min(roll_hi, std::sqrt(xi1_ * xi1_ + 2 * taper_length / rb));
}

double FlankWearProfile::depth(double xi) const {
  if (empty()) return 0.0;
  if (xi >= xi0_ && xi <= xi1_) return wear_->depth(xi);
  if (xi < xi0_ && hold_lo_) return h0_;
  if (xi > xi1_ && hold_hi_) return h1_;
  if (xi < xi0_ && xi > taper_lo_) {
    const double d = xi0_ - taper_lo_;
    return ramp((xi - taper_lo_) / d, h0_, wear_->slope(xi0_) * d);
  }
  if (xi > xi1_ && xi < taper_hi_) {
    const double d = taper_hi_ - xi1_;
    return ramp((taper_hi_ - xi) / d, h1_, -wear_->slope(xi1_) * d);
  }
  return 0.0;
}

EdgeRound edge_round(const std::function<Point2(double)>& flank, double roll_top, double roll_min,
                     double tip_radius, double radius, const std::string& gear) {
  // Inward normal: the unit normal that moves a flank point towards the tooth axis (the upper
  // flank has a positive polar angle in the tooth frame).
  auto centre_at = [&](double xi) {
    const double d = 1e-7;
    const Point2 a = flank(xi - d), b = flank(xi + d), p = flank(xi);
    double tx = b[0] - a[0], ty = b[1] - a[1];
    const double l = std::hypot(tx, ty);
    tx /= l, ty /= l;
    Point2 n{ty, -tx};
    const Point2 q{p[0] + 1e-6 * n[0], p[1] + 1e-6 * n[1]};
    if (std::atan2(q[1], q[0]) > std::atan2(p[1], p[0])) n = {-n[0], -n[1]};
    return Point2{p[0] + radius * n[0], p[1] + radius * n[1]};
  };
  // The centre lies on the circle of radius R_a - rho: f > 0 at the tip, < 0 further down.
  auto f = [&](double xi) {
    const Point2 c = centre_at(xi);
    return std::hypot(c[0], c[1]) - (tip_radius - radius);
  };
  double hi = roll_top, lo = roll_top;
  const double step = 0.02 * (roll_top - roll_min);
  while (f(lo) > 0) {
    lo -= step;
    if (lo <= roll_min || f(hi) <= 0)
      throw InputError(fmt::format("{}: a tip edge radius of {:.4g} mm does not fit the tooth tip "
                                   "(mesh.tip_edge_radius_mm too large for this tooth)", gear, radius * 1e3));
  }
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? hi : lo) = mid;
  }
  EdgeRound r;
  r.roll = 0.5 * (lo + hi);
  r.centre = centre_at(r.roll);
  r.flank_point = flank(r.roll);
  const double rc = std::hypot(r.centre[0], r.centre[1]);
  r.tip_point = {r.centre[0] * tip_radius / rc, r.centre[1] * tip_radius / rc};
  r.angle_tip = std::atan2(r.tip_point[1] - r.centre[1], r.tip_point[0] - r.centre[0]);
  r.angle_flank = std::atan2(r.flank_point[1] - r.centre[1], r.flank_point[0] - r.centre[0]);
  while (r.angle_flank < r.angle_tip) r.angle_flank += 2 * pi;
  if (r.angle_flank - r.angle_tip >= pi)
    throw InputError(fmt::format("{}: tip edge round of {:.4g} mm turns by more than 180 deg", gear, radius * 1e3));
  // The tip land must survive: the round's tip point below the tooth axis would eat it.
  if (!(r.tip_point[1] > 0))
    throw InputError(fmt::format("{}: a tip edge radius of {:.4g} mm consumes the whole tip land "
                                 "(mesh.tip_edge_radius_mm too large)", gear, radius * 1e3));
  return r;
}

GearOutline build_outline(const OutlineSpec& spec) {
  const analytic::ToothProfile& tp = *spec.profile;
  const analytic::GearGeometry& g = tp.gear();
  GearOutline out;
  out.name = spec.name;
  out.centre = spec.centre;
  out.bore_radius = spec.bore_radius;
  const Point2 C = spec.centre;
  const double rb = g.base_radius;

  const auto half_fine = tp.upper_half(spec.spacing_fine);
  const auto half_coarse = tp.upper_half(spec.spacing_coarse);

  // Worn drive flank in local coordinates: X(xi) - h(xi) n(xi).
  const FlankWearProfile* wear = spec.wear;
  const double tip_roll = tp.tip_roll();
  auto drive_local = [&tp, wear](double xi) { return worn_flank_point(tp, wear, xi); };

  // Fold check of the worn flank: depth below the radius of curvature r_b xi, slope small.
  if (spec.wear && !spec.wear->empty()) {
    const auto rolls = involute_rolls(tp.involute_roll_min(), tp.tip_roll(), rb, 1e-6);
    for (std::size_t i = 0; i < rolls.size(); ++i) {
      const double xi = rolls[i], h = spec.wear->depth(xi);
      if (h > 0.5 * rb * xi)
        throw InputError(fmt::format("{}: wear depth {:.4g} um at roll {:.5f} exceeds half the "
                                     "flank's radius of curvature ({:.4g} um): the worn flank "
                                     "would fold", spec.name, h * 1e6, xi, 0.5 * rb * xi * 1e6));
      if (i > 0) {
        const double ds = 0.5 * rb * (xi * xi - rolls[i - 1] * rolls[i - 1]);
        const double slope = (h - spec.wear->depth(rolls[i - 1])) / ds;
        // Regularity only needs h < r_b xi (above); a steep step is still flagged because a
        // normal offset no longer describes it (and check_outline catches any crossing).
        if (std::abs(slope) > 2.0)
          throw InputError(fmt::format("{}: wear depth changes by {:.3g} m per m of flank near roll "
                                       "{:.5f} (> 2): a step the normal offset cannot represent "
                                       "(taper room between the involute start and the wear table "
                                       "too short?)", spec.name, slope, xi));
      }
    }
  }

  // A worn tip: the worn flank meets the tip circle beyond the healthy tip roll; the tip arc
  // ends there, so flank and arc share one point.
  double xi_top = tip_roll, upper_tip_angle = tp.tip_angle();
  if (wear && wear->depth(tip_roll) > 0) {
    auto excess = [&](double xi) {
      const Point2 p = drive_local(xi);
      return std::hypot(p[0], p[1]) - g.tip_radius;
    };
    double lo = tip_roll, hi = tip_roll + 0.1;
    if (!(excess(lo) < 0 && excess(hi) > 0))
      throw InputError(fmt::format("{}: the worn flank does not reach the tip circle", spec.name));
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (excess(mid) < 0 ? lo : hi) = mid;
    }
    xi_top = hi;
    const Point2 p = drive_local(xi_top);
    upper_tip_angle = std::atan2(p[1], p[0]);
  }

  // Tip edge rounds: healthy (coast side, mirrored) and drive side (worn flank if worn). Only the
  // finely meshed teeth are rounded: the far teeth never touch, and their coarse elements cannot
  // span a sub-millimetre round without slivers (scaled Jacobian 0.09 at level 0).
  const double rho = spec.tip_edge_radius;
  EdgeRound round_coast, round_drive;
  struct TipEnds {  // where the flanks end and the tip land begins
    double xi_coast_top, lower_tip_angle, xi_top, upper_tip_angle;
  };
  const TipEnds sharp{tip_roll, tp.tip_angle(), xi_top, upper_tip_angle};
  TipEnds rounded = sharp;
  if (rho > 0) {
    round_coast = edge_round([&tp](double xi) { return tp.involute(xi); }, tip_roll, tp.involute_roll_min(),
                             g.tip_radius, rho, spec.name);
    round_drive = edge_round(drive_local, xi_top, tp.involute_roll_min(), g.tip_radius, rho, spec.name);
    rounded = {round_coast.roll, std::atan2(round_coast.tip_point[1], round_coast.tip_point[0]),
               round_drive.roll, std::atan2(round_drive.tip_point[1], round_drive.tip_point[0])};
  }
  // Arc of an edge round in the global frame, traversed counter-clockwise along the outline.
  auto round_curve = [&](const EdgeRound& r, bool coast, int label, bool fine, double spacing, auto glob) {
    OutlineCurve c;
    c.role = CurveRole::tip;
    c.tooth = label;
    c.fine = fine;
    c.edge_round = true;
    // Drive side: from the tip point to the flank point (about the centre, counter-clockwise);
    // coast side: the mirror image, from flank point to tip point.
    const double a0 = coast ? r.angle_flank : r.angle_tip, a1 = coast ? r.angle_tip : r.angle_flank;
    const Point2 ctr = r.centre;
    c.exact = [ctr, rho, a0, a1, coast, glob](double t) {
      const double a = a0 + (a1 - a0) * t;
      const Point2 q{ctr[0] + rho * std::cos(a), ctr[1] + rho * std::sin(a)};
      return glob(coast ? mirror(q) : q);
    };
    const int n = std::max(5, static_cast<int>(std::ceil(rho * std::abs(a1 - a0) / spacing)) + 1);
    for (int i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / (n - 1);
      c.params.push_back(t);
      c.points.push_back(c.exact(t));
    }
    return c;
  };

  // Present teeth in counter-clockwise order (far teeth may be removed).
  std::vector<ToothPlacement> present;
  std::vector<double> cut_angles;  // of the sector cuts, in chain order
  for (const auto& t : spec.teeth)
    if (spec.far_teeth == FarTeeth::coarse || contains(spec.fine_labels, t.label))
      present.push_back(t);
  if (present.empty()) throw InputError(fmt::format("{}: no teeth to model", spec.name));

  for (std::size_t k = 0; k < present.size(); ++k) {
    const double ang = present[k].angle;
    const int label = present[k].label;
    const bool fine = contains(spec.fine_labels, label);
    const bool rounded_tip = rho > 0 && fine;
    const auto [xi_coast_top, lower_tip_angle, xi_top, upper_tip_angle] = rounded_tip ? rounded : sharp;
    const double spacing = fine ? spec.spacing_fine : spec.spacing_coarse;
    const auto& half = fine ? half_fine : half_coarse;
    auto glob = [ang, C](const Point2& p) { return place(p, ang, C); };

    // Lower half, reversed: from the space before the tooth up to the tip (mirror image).
    for (auto it = half.rbegin(); it != half.rend(); ++it) {
      const auto& seg = *it;
      if (seg.kind == analytic::SegmentKind::tip || seg.kind == analytic::SegmentKind::root) continue;
      OutlineCurve c;
      c.tooth = label;
      c.fine = fine;
      if (seg.kind == analytic::SegmentKind::involute) {
        c.role = CurveRole::coast_flank;
        c.exact = [&tp, glob](double xi) { return glob(mirror(tp.involute(xi))); };
        for (double xi : involute_rolls(tp.involute_roll_min(), xi_coast_top, rb, spacing)) {
          c.params.push_back(xi);
          c.points.push_back(c.exact(xi));
        }
      } else {
        c.role = seg.kind == analytic::SegmentKind::fillet ? CurveRole::fillet
                                                             : CurveRole::straight_root;
        if (seg.kind == analytic::SegmentKind::fillet)
          c.exact = [&tp, glob](double nu) { return glob(mirror(tp.fillet(nu))); };
        else
          c.exact = [&tp, glob](double x) { return glob(mirror(tp.straight_root(x))); };
        for (std::size_t i = seg.points.size(); i-- > 0;) {
          c.params.push_back(seg.param[i]);
          c.points.push_back(glob(mirror(seg.points[i])));
        }
      }
      out.curves.push_back(std::move(c));
    }
    // Tip arc, whole. Teeth with a contact surface name their tip land and drive-side root
    // too: fem/ may extend contact over them (tip-corner contact near the zone switches).
    const bool surfaced = contains(spec.surface_labels, label);
    const std::size_t tip_first = out.curves.size();
    if (rounded_tip) out.curves.push_back(round_curve(round_coast, true, label, fine, spacing, glob));
    add_arcs(out.curves, CurveRole::tip, label, fine, C, g.tip_radius, ang - lower_tip_angle,
             ang + upper_tip_angle, spacing);
    if (rounded_tip) {
      out.curves.push_back(round_curve(round_drive, false, label, fine, spacing, glob));
      if (surfaced)  // the corners that touch near the zone switches get the contact mesh size
        for (const Point2& q : {round_drive.tip_point, round_drive.flank_point}) {
          out.refine_points.push_back(glob(q));
          out.corner_points.push_back(glob(q));
        }
    } else if (surfaced) {
      out.corner_points.push_back(glob(drive_local(xi_top)));
    }
    if (surfaced)
      for (std::size_t i = tip_first; i < out.curves.size(); ++i)
        out.curves[i].surface = fmt::format("{}_tip_{}", spec.name, label);
    // Drive flank (upper involute) from the tip down, split at the requested rolls.
    {
      std::vector<double> cuts = {xi_top};
      std::vector<double> splits;
      for (const auto& [l, xi] : spec.split_rolls)
        if (l == label && xi > tp.involute_roll_min() + 1e-9 && xi < xi_top - 1e-9)
          splits.push_back(xi);
      if (contains(spec.surface_labels, label))
        for (const auto& [lo, hi] : spec.corner_roll_ranges)
          for (double xi : {lo, hi})
            if (xi > tp.involute_roll_min() + 1e-9 && xi < xi_top - 1e-9) splits.push_back(xi);
      std::sort(splits.rbegin(), splits.rend());
      cuts.insert(cuts.end(), splits.begin(), splits.end());
      cuts.push_back(tp.involute_roll_min());
      const std::string surface =
          contains(spec.surface_labels, label) ? fmt::format("{}_flank_{}", spec.name, label) : "";
      for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
        OutlineCurve c;
        c.role = CurveRole::drive_flank;
        c.tooth = label;
        c.fine = fine;
        c.surface = surface;
        c.contact_refine = spec.refine_surface_flanks && !surface.empty();
        for (const auto& [lo, hi] : spec.corner_roll_ranges)
          if (!surface.empty() && std::min(cuts[i], cuts[i + 1]) >= lo - 1e-9 && std::max(cuts[i], cuts[i + 1]) <= hi + 1e-9)
            c.corner_refine = true;
        c.exact = [drive_local, glob](double xi) { return glob(drive_local(xi)); };
        for (double xi : involute_rolls(cuts[i], cuts[i + 1], rb, spacing)) {
          c.params.push_back(xi);
          c.points.push_back(c.exact(xi));
        }
        out.curves.push_back(std::move(c));
      }
      if (contains(spec.end_refine_labels, label)) {
        for (double xi : {xi_top, tp.involute_roll_min()}) out.refine_points.push_back(glob(drive_local(xi)));
        if (spec.end_corner_refine) out.corner_points.push_back(glob(drive_local(tp.involute_roll_min())));
      }
    }
    // Upper fillet / straight root. Wear left at the involute's lower end runs on into the first
    // root curve: cut off at the junction it would leave a step of that depth, which the mesh
    // resolves only as finely as its first element (a contact on the lip then stiffened with
    // every level).
    bool first_root = true;
    for (const auto& seg : half) {
      if (seg.kind != analytic::SegmentKind::fillet && seg.kind != analytic::SegmentKind::straight_root)
        continue;
      OutlineCurve c;
      c.tooth = label;
      c.fine = fine;
      c.role = seg.kind == analytic::SegmentKind::fillet ? CurveRole::fillet : CurveRole::straight_root;
      if (surfaced) c.surface = fmt::format("{}_root_{}", spec.name, label);
      std::function<Point2(double)> local;
      if (seg.kind == analytic::SegmentKind::fillet)
        local = [&tp](double nu) { return tp.fillet(nu); };
      else
        local = [&tp](double x) { return tp.straight_root(x); };
      const double xi_lo = tp.involute_roll_min();
      const double h_lo = wear ? wear->depth(xi_lo) : 0.0;
      bool worn_root = false;
      if (first_root && h_lo > 0 && seg.param.size() > 1) {
        const double dxi = 1e-6, ds = 0.5 * rb * ((xi_lo + dxi) * (xi_lo + dxi) - xi_lo * xi_lo);
        const double dh_ds = (wear->depth(xi_lo + dxi) - h_lo) / ds;
        worn_root = true;
        local = worn_root_curve(local, seg.param.front(), seg.param.back(), tp.involute_normal(xi_lo),
                                h_lo, dh_ds, wear->taper_length());
      }
      const bool first = first_root;
      first_root = false;
      c.exact = [local, glob](double p) { return glob(local(p)); };
      for (std::size_t i = 0; i < seg.points.size(); ++i) {
        c.params.push_back(seg.param[i]);
        c.points.push_back(worn_root ? c.exact(seg.param[i]) : glob(seg.points[i]));
      }
      if (worn_root) resolve_samples(c, 10e-9);
      if (first && surfaced && spec.corner_root_radius > 0) split_at_radius(c, C, spec.corner_root_radius, out.curves);
      out.curves.push_back(std::move(c));
    }
    // Root arc to the next present tooth.
    const auto& next = present[(k + 1) % present.size()];
    double a_next = next.angle;
    while (a_next <= ang + 1e-12) a_next += 2 * pi;
    const double a0 = ang + tp.root_angle(), a1 = a_next - tp.root_angle();
    if (a1 - a0 > 1e-9) {
      // Fine only between two neighbouring fine teeth (not the long arc over removed teeth).
      const bool adjacent = a_next - ang < 2 * pi / g.teeth * 1.5;
      const bool arc_fine = fine && adjacent && contains(spec.fine_labels, next.label);
      const double spacing = arc_fine ? spec.spacing_fine : spec.spacing_coarse;
      if (spec.sectors) {
        const double mid = 0.5 * (a0 + a1);
        add_arcs(out.curves, CurveRole::root, label, arc_fine, C, g.root_radius, a0, mid, spacing);
        out.sector_cuts.push_back({out.curves.size(), 0});
        cut_angles.push_back(mid);
        add_arcs(out.curves, CurveRole::root, label, arc_fine, C, g.root_radius, mid, a1, spacing);
      } else {
        add_arcs(out.curves, CurveRole::root, label, arc_fine, C, g.root_radius, a0, a1, spacing);
      }
    } else if (spec.sectors) {  // the fillets meet on the root circle: cut at their junction
      out.sector_cuts.push_back({out.curves.size(), 0});
      cut_angles.push_back(a0);
    }
  }
  // Snap shared end points so consecutive curves meet exactly (the closed forms agree to
  // rounding; Gmsh needs one point per junction).
  for (std::size_t i = 0; i < out.curves.size(); ++i) {
    auto& a = out.curves[i];
    auto& b = out.curves[(i + 1) % out.curves.size()];
    b.points.front() = a.points.back();
  }
  // Bore: four quarter arcs, or arcs between the sector cuts' angles (at most a quarter turn).
  for (auto& cut : out.sector_cuts) cut.outline %= out.curves.size();
  if (out.sector_cuts.size() >= 2) {
    for (std::size_t i = 1; i < cut_angles.size(); ++i)
      while (cut_angles[i] <= cut_angles[i - 1]) cut_angles[i] += 2 * pi;
    if (cut_angles.back() - cut_angles.front() >= 2 * pi - 1e-9)
      throw InputError(fmt::format("{}: sector cuts do not turn once round the gear", spec.name));
    cut_angles.push_back(cut_angles.front() + 2 * pi);
    for (std::size_t i = 0; i + 1 < cut_angles.size(); ++i) {
      out.sector_cuts[i].bore = out.bore.size();
      add_arcs(out.bore, CurveRole::bore, 0, false, C, spec.bore_radius, cut_angles[i], cut_angles[i + 1],
               spec.spacing_coarse, pi / 2);
    }
  } else {
    out.sector_cuts.clear();
    for (int q = 0; q < 4; ++q)
      out.bore.push_back(arc_curve(CurveRole::bore, 0, false, C, spec.bore_radius, q * pi / 2,
                                   (q + 1) * pi / 2, spec.spacing_coarse));
  }
  for (std::size_t i = 0; i + 1 < out.bore.size(); ++i)  // one point per junction, as on the outline
    out.bore[i + 1].points.front() = out.bore[i].points.back();
  out.bore.back().points.back() = out.bore.front().points.front();
  return out;
}

void check_outline(const GearOutline& o, const std::string& context) {
  if (o.curves.empty()) throw InputError(fmt::format("{}: {} outline is empty", context, o.name));
  struct Seg { Point2 a, b; std::size_t curve, index; };
  std::vector<Seg> segs;
  for (std::size_t i = 0; i < o.curves.size(); ++i) {
    const auto& c = o.curves[i];
    if (c.points.size() < 2)
      throw InputError(fmt::format("{}: {} outline curve {} ({}) has fewer than 2 points", context,
                                   o.name, i, role_name(c.role)));
    const auto& next = o.curves[(i + 1) % o.curves.size()];
    const double gap = std::hypot(c.points.back()[0] - next.points.front()[0],
                                  c.points.back()[1] - next.points.front()[1]);
    if (gap > 0)
      throw InputError(fmt::format("{}: {} outline is not closed: curve {} ({}, tooth {}) ends "
                                   "{:.3g} m from the start of the next", context, o.name, i,
                                   role_name(c.role), c.tooth, gap));
    for (std::size_t j = 0; j + 1 < c.points.size(); ++j) {
      if (c.points[j] == c.points[j + 1])
        throw InputError(fmt::format("{}: {} outline curve {} ({}) has a repeated point", context,
                                     o.name, i, role_name(c.role)));
      segs.push_back({c.points[j], c.points[j + 1], i, segs.size()});
    }
    for (const auto& p : c.points) {
      const double r = std::hypot(p[0] - o.centre[0], p[1] - o.centre[1]);
      if (!(r > o.bore_radius * (1 + 1e-9)))
        throw InputError(fmt::format("{}: {} outline reaches the bore (radius {:.6g} mm at "
                                     "{:.6g} mm)", context, o.name, o.bore_radius * 1e3, r * 1e3));
    }
  }
  // Sweep over x: only segments whose x ranges overlap are tested.
  const std::size_t n = segs.size();
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  auto xmin = [&](std::size_t i) { return std::min(segs[i].a[0], segs[i].b[0]); };
  auto xmax = [&](std::size_t i) { return std::max(segs[i].a[0], segs[i].b[0]); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return xmin(a) < xmin(b) || (xmin(a) == xmin(b) && a < b);
  });
  for (std::size_t ii = 0; ii < n; ++ii) {
    const std::size_t i = order[ii];
    for (std::size_t jj = ii + 1; jj < n && xmin(order[jj]) <= xmax(i); ++jj) {
      const std::size_t j = order[jj];
      const std::size_t lo = std::min(i, j), hi = std::max(i, j);
      if (hi == lo + 1 || (lo == 0 && hi == n - 1)) continue;  // neighbours share an end point
      if (segments_cross(segs[i].a, segs[i].b, segs[j].a, segs[j].b)) {
        const auto& ci = o.curves[segs[i].curve];
        const auto& cj = o.curves[segs[j].curve];
        throw InputError(fmt::format("{}: {} outline intersects itself: {} of tooth {} crosses {} "
                                     "of tooth {} near ({:.6g}, {:.6g}) mm", context, o.name,
                                     role_name(ci.role), ci.tooth, role_name(cj.role), cj.tooth,
                                     segs[i].a[0] * 1e3, segs[i].a[1] * 1e3));
      }
    }
  }
}

}  // namespace gearval::meshing
