#pragma once
// The vertical (the direction opposite gravity): the one a capture's file states or implies, and
// an estimate from the motion itself.
//
// The floor rule: a body stands, walks, crawls or lies on a floor; in every frame its lowest
// marker touches or nearly touches it, whichever marker that is (the stance foot, a paw, the
// back of a subject lying down). So the height of the lowest marker, min_m n . P_m(f), is nearly
// constant over the frames when n is the vertical, and those lowest points (the contacts) lie on
// a plane. EstimateVertical works on at most 300 frames:
//  1. the robust spread (P90 - P10) of the contact height over 4 000 directions of the sphere
//     (Fibonacci lattice);
//  2. the 12 best directions at least 15 degrees apart as seeds (a walk along x makes every
//     direction that tilts toward x look bad, so the minimum is a narrow valley that one seed
//     can miss);
//  3. each seed refined: the plane fitted to its contacts (least squares, frames whose contact
//     is more than 3 robust sd above or below the median left out: flight phases, jumps),
//     repeated while it lowers the spread, then a pattern search on the spread itself;
//  4. the refined direction of least spread among those whose contacts spread over a floor:
//     their second principal sd across the plane at least 10 times their height spread and at
//     least 5 mm (a single marker that stays lowest and still, such as the fixed point of a
//     hanging body, says nothing about the floor's tilt).
// Each direction's lowest heights are searched only among the points that can be lowest along
// it (caps of directions: structure/internal/floor_points.h), with the same results as over all.
// The sign comes with it (along -n the "lowest" marker is the highest, whose height varies with
// head and arm motion). Confident when the contacts span a floor and the spread is under half
// the spread along -n and under half the best spread more than 30 degrees away. It finds the
// file's vertical with confidence in 8 of the real recordings and is not confident in the rest
// (static trials, running with flight phases; README); on fbm's synthetic captures, which rest
// on a floor (synth/motion.h), it is right whenever confident (tests). A subject lying down is
// handled the same way (its back or side is on the floor). A body hanging from a point that moves
// (the chains of synth/rigid_chain.h) looks to the rule like one standing on the ceiling: it then
// finds the vertical inverted, with confidence; state the vertical for such captures (--up).

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fbm/core/capture.h"
#include "fbm/core/trajectories.h"

namespace fbm {

struct VerticalEstimate {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  // unit vector, file coordinates
  double floor_spread_mm = 0.0;                   // P90 - P10 of the lowest marker's height along up
  double ratio_opposite = 0.0;                    // spread along up / spread along -up
  double ratio_other = 0.0;                       // spread along up / best spread > 30 deg away
  double contact_extent_mm = 0.0;                 // the contacts' second principal sd across the floor
  bool spans_floor = false;                       // contact_extent_mm >= max(5, 10 x floor_spread_mm)
  int frames_used = 0;
  std::string nearest_axis;                       // "+x", "-y", ... the file axis nearest to up
  double angle_to_axis_deg = 0.0;
  bool confident = false;  // spans_floor, ratio_opposite < 0.5 and ratio_other < 0.5

  bool operator==(const VerticalEstimate&) const = default;  // every field, exactly
};

// Uses frames with at least half the markers valid; fewer than 3 such frames: z-up, not
// confident. The lattice's spreads are computed on `num_threads` threads (0: all hardware
// threads); the result does not depend on it.
VerticalEstimate EstimateVertical(const Trajectories& trajectories, int num_threads = 0);

// The file axis nearest to a direction, with its sign ("+x", "-z", ...); the angle between them
// in degrees to *angle_deg when given.
std::string NearestAxisName(const Eigen::Vector3d& direction, double* angle_deg = nullptr);

// The vertical of a file's format convention: TRC +y (as OpenSim writes it), C3D and TSV +z.
Eigen::Vector3d ConventionalVertical(const Capture& capture);

// The axis a C3D file states as shown upwards (POINT:Y_SCREEN, "+Z", "-Y", ...), when it has
// one. A display convention, not a statement about gravity (ezc3d's Qualisys.c3d says -Z for a
// z-up capture), so fbm records it and compares, but does not act on it.
std::optional<Eigen::Vector3d> StatedScreenVertical(const Capture& capture);
// POINT:X_SCREEN or POINT:Y_SCREEN as a signed axis, when the file states it.
std::optional<Eigen::Vector3d> StatedScreenAxis(const Capture& capture, const std::string& name);

}  // namespace fbm
