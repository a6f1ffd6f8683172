// Parametric icebreaker hull: the stand-in for the paper's Snow Dragon, whose
// lines are not public. The hull is a stack of waterlines ("rings") joined by triangle
// strips and closed by a flat bottom and a flat deck:
//
//   plan view of one waterline (starboard half, y >= 0):
//
//     stern point      run       parallel midbody      bow (entrance)        stem
//        *------------------=====================-------------------------*
//        |<-- run_length -->|<- midbody_length ->|<----- bow_length ----->|
//
//   bow:  straight wedge at the entrance half-angle alpha from the stem to 60 % of the
//         half-breadth, then a quadratic Bezier tangent to the wedge and to the midbody;
//   run:  parabola y = b (1 - (1 - s)^2) from the stern point;
//   stem and stern: straight lines in the profile, stem raked at phi from the horizontal;
//   section: vertical sides with a circular bilge of radius bilge_radius, flat bottom.
//
// The result is closed and outward-wound, in the body frame of docs/model.md#conventions (x = 0
// midship of the waterline length, z = 0 at the waterline, keel at z = -draught).
#pragma once

#include "icedem/ship/mesh.hpp"

namespace icedem::ship {

struct IcebreakerDesign {
  double length = 160.0;                  ///< m, waterline length
  double beam = 27.0;                     ///< m, waterline (= maximum) beam
  double depth = 14.0;                    ///< m, keel to deck
  double draught = 9.0;                   ///< m, keel to waterline
  double stem_angle_deg = 25.0;           ///< deg, stem rake from the horizontal
  double entrance_angle_deg = 30.0;       ///< deg, waterline half-angle at the stem (to B/4)
  double bow_length = 70.0;               ///< m, waterline stem to start of midbody
  double parallel_midbody_length = 50.0;  ///< m
  double stern_angle_deg = 45.0;          ///< deg, stern profile rake from the horizontal
  double bilge_radius = 2.0;              ///< m

  // Resolution, segments per part. Rings (waterline levels) = 1 + bilge + below + above;
  // vertices = rings x 2 (bow_wedge + bow_curve + midbody + run); triangles = 2 V - 4.
  int bow_wedge_segments = 6;
  int bow_curve_segments = 12;
  int midbody_segments = 8;
  int run_segments = 11;
  int bilge_segments = 2;  ///< rings across the bilge arc
  int below_segments = 4;  ///< rings between the bilge top and the waterline
  int above_segments = 3;  ///< rings between the waterline and the deck
};

/// Multiplies every length of the design by `scale` (angles and resolution unchanged).
IcebreakerDesign scaled(const IcebreakerDesign& design, double scale);

/// Multiplies every segment count by `factor` (at least 1 each).
IcebreakerDesign refined(const IcebreakerDesign& design, double factor);

/// Builds the hull. Throws std::invalid_argument for inconsistent designs (e.g. the bow
/// length plus midbody longer than the ship, an entrance angle too blunt to fit the bow
/// length, the stem or stern line leaving the hull).
TriangleMesh generateIcebreakerHull(const IcebreakerDesign& design);

}  // namespace icedem::ship
