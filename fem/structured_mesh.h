// Structured meshes with exact answers, for self-tests of the FE chain (deck -> ccx -> parse):
// a thick annulus in torsion (Lamé), a 2-D Hertz line contact (cylinder on a flat) and a beam in
// pure bending.
#pragma once
#include "meshing/mesh_model.h"

namespace gearval::fem {

// Annulus a <= r <= b (radii [m]) with `radial` x `circumferential` quads (quad4, or quad8 if
// `quadratic`). Node sets "hub" (r = a) and "rim" (r = b).
// Exact rotation of the hub under torque T with the rim fixed: T/(4 pi G t) (1/a^2 - 1/b^2).
meshing::Mesh annulus_mesh(double a, double b, int radial, int circumferential, bool quadratic);

// Half model (x >= 0) of a cylinder of radius R pressed on a flat block, touching at the origin.
// Cylinder body 0: x in [0, width], y from the circle R - sqrt(R^2 - x^2) up to `height`; block
// body 1: x in [0, width], y in [-height, 0]. Both graded geometrically from `size_at_contact`
// [m] at the contact point. Node sets: "top" (cylinder y = height), "bottom" (block y = -height),
// "symmetry" (x = 0, without the "top" corner); surfaces "cylinder" (slave) and "flat" (master).
meshing::Mesh hertz_mesh(double radius, double width, double height, double size_at_contact, int cells_x,
                         int cells_y);

// Beam 0 <= x <= length, -depth/2 <= y <= depth/2 of `cells_x` x `cells_y` quads (quad8 if
// `quadratic`; cells_y even). Node sets "left" (x = 0), "centre" (the node at the origin) and
// "right" (x = length, bottom to top).
meshing::Mesh beam_mesh(double length, double depth, int cells_x, int cells_y, bool quadratic);

// Geometric grading: n + 1 points from 0 to length, first interval h0 (h0 * n <= length).
std::vector<double> graded_points(double length, double h0, int n);

}  // namespace gearval::fem
