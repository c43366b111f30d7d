#pragma once
// The vertical a capture's file states or implies. The TDCB order needs the lab's vertical; a
// detection from the motion itself is future work (a floor rule alone fails: in straight walking
// the lateral extreme of the body is as steady as its lowest point, see README).

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "fbm/core/capture.h"
#include "fbm/core/trajectories.h"

namespace fbm {

// The vertical a file states or implies: C3D POINT:Y_SCREEN ("+Z", "+Y", ...: the axis shown
// upwards), else the format's convention (TRC: +y as OpenSim writes; C3D and TSV: +z). `source`
// says which ("POINT:Y_SCREEN", "convention of .trc", ...).
Eigen::Vector3d FileVertical(const Capture& capture, std::string* source);

}  // namespace fbm
