#pragma once
// The vertical (the direction opposite gravity): the one a capture's file states or implies, and
// an estimate from the motion itself.
//
// The floor rule: a body stands, walks, crawls or lies on a floor; in every frame its lowest
// marker touches or nearly touches it, whichever marker that is (the stance foot, a paw, the
// back of a subject lying down). So the height of the lowest marker, min_m n . P_m(f), is nearly
// constant over the frames when n is the vertical. EstimateVertical takes the unit vector n that
// minimises the robust spread (P90 - P10) of that height over at most 300 frames: a search over
// 4 000 directions of the sphere (Fibonacci lattice), then a local refinement; the sign comes
// with it (along -n the "lowest" marker is the highest, whose height varies with head and arm
// motion). It needs physical floor contact: it finds the file's vertical in 6 of 7 real
// recordings with a known vertical (README), but fbm's synthetic motions keep the root's height
// and have no foot contact, and there it comes out inverted or horizontal. A body hanging from a
// fixed point gives the fixed point as the floor. So it is an option (`--up auto`), and the
// pipeline uses it to warn when the file's vertical looks wrong.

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
  int frames_used = 0;
  std::string nearest_axis;                       // "+x", "-y", ... the file axis nearest to up
  double angle_to_axis_deg = 0.0;
  bool confident = false;                         // ratio_opposite < 0.5 and ratio_other < 0.5
};

// Uses frames with at least half the markers valid; fewer than 3 such frames: z-up, not
// confident.
VerticalEstimate EstimateVertical(const Trajectories& trajectories);

// The file axis nearest to a direction, with its sign ("+x", "-z", ...); the angle between them
// in degrees to *angle_deg when given.
std::string NearestAxisName(const Eigen::Vector3d& direction, double* angle_deg = nullptr);

// The vertical of a file's format convention: TRC +y (as OpenSim writes it), C3D and TSV +z.
Eigen::Vector3d ConventionalVertical(const Capture& capture);

// The axis a C3D file states as shown upwards (POINT:Y_SCREEN, "+Z", "-Y", ...), when it has
// one. A display convention, not a statement about gravity (ezc3d's Qualisys.c3d says -Z for a
// z-up capture), so fbm records it and compares, but does not act on it.
std::optional<Eigen::Vector3d> StatedScreenVertical(const Capture& capture);

}  // namespace fbm
