// Boundary of one gear body in the global frame, as a closed counter-clockwise chain of curves
// (tooth flanks, fillets, tip and root arcs) plus the bore circle: the input to Gmsh.
// Every curve carries its exact parametric form, so mesh nodes can be put back on the true
// (possibly worn) profile after meshing, and its sampled points for the splines and checks.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "analytic/tooth_profile.h"
#include "analytic/wear_state.h"
#include "meshing/mesh_settings.h"

namespace gearval::meshing {

using analytic::Point2;

enum class CurveRole { drive_flank, coast_flank, fillet, straight_root, tip, root, bore };
const char* role_name(CurveRole r);

struct OutlineCurve {
  CurveRole role = CurveRole::tip;
  int tooth = 0;            // tooth label (= GearPair pair index near the mesh zone)
  bool fine = false;        // belongs to a tooth modelled finely
  bool circle = false;      // arc of a circle about the gear centre (tip, root, bore)
  std::vector<Point2> points;  // global [m]; first/last shared exactly with the neighbours
  std::vector<double> params;  // curve parameter per point (roll for flanks, polar angle for arcs)
  std::function<Point2(double)> exact;  // param -> global point on the true curve
  std::string surface;      // contact surface name ("" if none)
  bool edge_round = false;  // arc of a tip edge round (meshed at SizeField::h_round)
  bool contact_refine = false;  // meshed at the contact size along its whole length
  bool corner_refine = false;   // meshed at the corner size along its whole length
};

struct GearOutline {
  std::string name;          // "pinion" or "wheel"
  Point2 centre{};
  double bore_radius = 0;
  std::vector<OutlineCurve> curves;  // closed chain, counter-clockwise, excluding the bore
  std::vector<OutlineCurve> bore;    // bore circle, split into arcs < pi
  std::vector<Point2> refine_points; // kinematic contact points on this gear's flanks
  // Drive-side tip corners of the teeth with a contact surface (both ends of the round if the
  // tip is rounded): where load-extended contact bears beside the zone switches.
  std::vector<Point2> corner_points;
  // Interior cut lines from the start point of curves[outline] to the start point of bore[bore]
  // (OutlineSpec::sectors), in chain order; empty: the body is one surface.
  struct SectorCut {
    std::size_t outline = 0, bore = 0;
  };
  std::vector<SectorCut> sector_cuts;
};

// Wear depth along the normal of one flank, tapered smoothly (C1) to zero outside the tabulated
// range so the worn curve has no step where the wear table starts (e.g. at the lowest point of
// contact); held constant instead where the involute ends within a quarter taper length. Depth
// left at the involute's lower end (held, or a table that starts in the undercut) is tapered to
// zero along the root curve by build_outline.
class FlankWearProfile {
 public:
  FlankWearProfile() = default;
  // roll_lo/roll_hi: the involute's roll range on this gear (the taper must stay inside it);
  // base_radius [m] converts roll to arc length s = r_b xi^2 / 2; taper_length [m] of arc.
  FlankWearProfile(const analytic::WearProfile* wear, double roll_lo, double roll_hi,
                   double base_radius, double taper_length);
  double depth(double roll) const;  // [m]
  bool empty() const { return wear_ == nullptr || wear_->empty(); }
  double taper_lo() const { return taper_lo_; }  // roll where the lower taper starts
  double taper_length() const { return taper_length_; }  // [m] of arc

 private:
  const analytic::WearProfile* wear_ = nullptr;
  double xi0_ = 0, xi1_ = 0, taper_lo_ = 0, taper_hi_ = 0, h0_ = 0, h1_ = 0, taper_length_ = 0;
  bool hold_lo_ = false, hold_hi_ = false;
};

struct ToothPlacement {
  double angle = 0;  // polar angle of the tooth centre line in the global frame [rad]
  int label = 0;     // tooth label
};

struct OutlineSpec {
  std::string name;
  const analytic::ToothProfile* profile = nullptr;
  Point2 centre{};
  double bore_radius = 0;
  std::vector<ToothPlacement> teeth;   // all z teeth, increasing angle (counter-clockwise)
  std::vector<int> fine_labels;        // teeth modelled finely
  FarTeeth far_teeth = FarTeeth::coarse;
  const FlankWearProfile* wear = nullptr;  // drive-flank wear (nullptr = healthy)
  std::vector<int> surface_labels;     // teeth whose drive flank gets a contact surface
  std::vector<std::pair<int, double>> split_rolls;  // (label, roll): vertex on the drive flank
  double spacing_fine = 0.2e-3, spacing_coarse = 1e-3;  // spline sample spacing [m]
  double tip_edge_radius = 0;  // [m] round on both tip corners of every fine tooth; 0 = sharp
  // Teeth whose drive-flank ends (involute start, tip corner) become refinement centres: where
  // a pair's kinematic contact lies off the involutes (undercut), the load goes through them.
  std::vector<int> end_refine_labels;
  // Those teeth's involute starts also become corner_points (the undercut lip is a convex edge).
  bool end_corner_refine = false;
  // Every drive flank with a contact surface is meshed at the contact size along its whole length
  // (a mesh valid at every pinion rotation, placed by a rigid rotation), instead of around
  // refine_points only.
  bool refine_surface_flanks = false;
  // Roll ranges of those drive flanks meshed at the corner size (where the other gear's tip
  // corner passes over the rotations of a mesh period); the flank is split at their ends.
  std::vector<std::pair<double, double>> corner_roll_ranges;
  // The drive-side root curve of those teeth from the involute start down to this radius [m] at the
  // corner size too (an undercut whose involute starts above the lowest point of contact: the
  // other gear's tip corner bears on the root curve there); 0 = none.
  double corner_root_radius = 0;
  // Cut the body into one sector per tooth, by radial lines from the middle of each root arc to
  // the bore: Gmsh's Blossom recombination grows faster than linearly with a surface's triangle
  // count, so meshing a whole gear as one surface costs several times its sectors' sum.
  bool sectors = false;
};

// A circular round of radius rho tangent to the upper (drive) flank X(xi) and to the tip circle,
// in the tooth frame: the flank ends at `roll`, the tip circle starts at `tip_point`.
struct EdgeRound {
  double roll = 0;
  Point2 centre{}, flank_point{}, tip_point{};
  double angle_tip = 0, angle_flank = 0;  // about the centre, counter-clockwise from tip to flank
};
// Throws InputError if the round does not fit on the flank below `roll_top` (the flank's end on
// the tip circle).
EdgeRound edge_round(const std::function<Point2(double)>& flank, double roll_top, double roll_min,
                     double tip_radius, double radius, const std::string& gear);

// Builds the outline; throws InputError if the worn flank would fold (wear deeper than the
// radius of curvature, or steeper than the profile).
GearOutline build_outline(const OutlineSpec& spec);

// Closed chain, consecutive curves joined, no two segments crossing, bore strictly inside.
// Throws InputError naming the first offending curve.
void check_outline(const GearOutline& outline, const std::string& context);

// Wear depth on the drive-side root curve `s` [m] of arc below the involute start, where the worn
// outline tapers the depth the flank ends with (h0 = wear.depth(involute start)) to zero over the
// taper length, C1 (the offset build_outline applies to the root curve).
double root_wear_depth(const FlankWearProfile& wear, const analytic::ToothProfile& tp, double s);

// Worn drive (upper) flank in the tooth frame: X(xi) - h(xi) n(xi), depth held beyond the tip.
Point2 worn_flank_point(const analytic::ToothProfile& tp, const FlankWearProfile* wear, double xi);

// Local tooth point rotated by `angle` about the origin and shifted to `centre`.
Point2 place(const Point2& local, double angle, const Point2& centre);

}  // namespace gearval::meshing
