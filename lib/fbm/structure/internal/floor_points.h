#pragma once
// The point sets and kernels of the floor rule's search (vertical.cc): the sampled frames'
// points, each frame's lowest height along a direction and its lowest point, and caps of
// directions, which let directions near each other search only the points that can be lowest
// along them, with the same results. Compiled without FMA contraction (lib/CMakeLists.txt), so
// the heights are the same doubles on every CPU.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "fbm/core/internal/parallel.h"
#include "fbm/core/trajectories.h"
#include "fbm/structure/vertical.h"

namespace fbm::internal {

// The sampled frames' points, coordinate by coordinate (frame k's points are [offset[k],
// offset[k + 1]), in marker order): every `step`-th frame from 0 where at least half of the
// markers (and one) are valid. A cap's points (CapPoints) have arrays as long as all the
// points', of which only the first offset.back() are its own: default-initialised, so that the
// pages a cap never reaches are never touched.
struct FramePoints {
  std::vector<double, DefaultInitAllocator<double>> x, y, z;
  std::vector<std::size_t> offset{0};
  // Per frame, a margin far above the rounding of its heights and of the caps' bounds: 1e-9 of
  // its largest |x| + |y| + |z| (each is computed within a few 1e-16 of that).
  std::vector<double> margin;

  // A cap's points again as slots, for LowestHeights (empty, slots == 0, for all the points):
  // slot s of frame k at s * NumFrames() + k, each frame's first `slots` points, a frame with
  // fewer repeating its first. Frames with more points than slots are listed in `overflow`; a
  // cap whose frames need more than 4 slots has none.
  // Frame by frame, the few points of a cap (3-8 on average in the lattice's caps) kept the
  // loops over points from vectorising; the slots are read four frames at a time.
  int slots = 0;
  std::vector<double, DefaultInitAllocator<double>> sx, sy, sz;
  std::vector<std::size_t> overflow;

  FramePoints() = default;
  FramePoints(const Trajectories& t, int step);

  std::size_t NumFrames() const { return offset.size() - 1; }
  Eigen::Vector3d Point(std::size_t i) const { return {x[i], y[i], z[i]}; }
};

// Each frame's lowest height n . p of its points into lowest[k] (NumFrames() values), in Eigen's
// order of operations for n.dot(p) of 3-vectors: the same doubles as that (from the slots where
// a cap has them).
void LowestHeights(const FramePoints& frames, const Eigen::Vector3d& n, double* lowest);

// The lowest point along n of every frame (the first of equals).
std::vector<Eigen::Vector3d> ContactPoints(const FramePoints& frames, const Eigen::Vector3d& n);

// The points of each frame of `all` that can be lowest along some unit direction n within chord
// distance `chord` of the unit vector `centre`, in their order, into *cap (whose arrays only grow,
// so that a cap rebuilt reuses them; `scratch` likewise). With q the frame's lowest point along
// the centre, n . (p - q) >= centre . (p - q) - chord |p - q| (Cauchy-Schwarz), so a point p for
// which that bound exceeds the frame's margin is above q along every such n: never lowest nor
// tied with the lowest, its computed height above q's. LowestHeights and ContactPoints along any
// such n are then the same on the cap as on all the points. Kept: the points in the cone of
// half-angle acos(chord) below q around -centre, and those beside it; a bound that is not a
// number (a non-finite coordinate) keeps the point.
void CapPoints(const FramePoints& all, const Eigen::Vector3d& centre, double chord, FramePoints* cap,
               std::vector<double>* scratch);

// The points to search along directions near each other (a refinement's steps): those of a cap
// of chord 0.1 (5.7 degrees) around the first direction asked, built anew around a direction
// that falls outside it (without `caps`, all the points). One per thread.
class NearbyPoints {
 public:
  static constexpr double kChord = 0.1;
  explicit NearbyPoints(const FramePoints& all, bool caps = true) : all_(all), caps_(caps) {}
  const FramePoints& For(const Eigen::Vector3d& n);

 private:
  const FramePoints& all_;
  bool caps_;
  FramePoints cap_;
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  bool built_ = false;
  std::vector<double> scratch_;
};

// EstimateVertical (vertical.h) with the caps (`caps`: what it uses) or with every direction
// searched on all the points, the reference its tests compare it with.
VerticalEstimate EstimateVertical(const Trajectories& t, int num_threads, bool caps);

}  // namespace fbm::internal
