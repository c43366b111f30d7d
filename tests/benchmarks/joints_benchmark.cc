// Speed of the joint stage: segment poses, one SCoRE fit, and the whole `fbm joints` work
// (poses, all pair fits, the link fits) on a rigid chain of 10 segments (0.5 mm noise, 100 Hz),
// generated once from a fixed seed.
#include <benchmark/benchmark.h>

#include <map>

#include "fbm/joints/model_joints.h"
#include "fbm/synth/rigid_chain.h"

namespace {

struct Chain {
  fbm::Capture capture;
  fbm::FbmModel model;  // the true groups and tree
};

const Chain& MakeChain(int markers_per_segment, int frames) {
  static std::map<std::pair<int, int>, Chain> cache;
  auto it = cache.find({markers_per_segment, frames});
  if (it == cache.end()) {
    fbm::synth::RigidChainOptions o;
    o.num_segments = 10;
    o.markers_per_segment = markers_per_segment;
    o.noise_mm = 0.5;
    o.amplitude_deg = 30;
    o.seconds = frames / 100.0;
    o.seed = 42;
    fbm::synth::RigidChainTruth truth;
    Chain c;
    c.capture = fbm::synth::GenerateRigidChain(o, &truth);
    c.model.markers = c.capture.labels;
    for (int s = 0; s < o.num_segments; ++s) {
      fbm::FbmGroup g;
      g.id = s;
      g.parent = truth.segment_parent[static_cast<std::size_t>(s)];
      for (std::size_t i = 0; i < truth.marker_segment.size(); ++i) {
        if (truth.marker_segment[i] == s) g.markers.push_back(static_cast<int>(i));
      }
      c.model.groups.push_back(g);
    }
    it = cache.emplace(std::pair{markers_per_segment, frames}, std::move(c)).first;
  }
  return it->second;
}

void BM_SegmentPoses(benchmark::State& state) {
  const Chain& c = MakeChain(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const std::vector<int>& markers = c.model.groups[1].markers;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fbm::ComputeSegmentPoses(fbm::SegmentPosesOptions{}, c.capture.points, markers, 0).NumValidFrames());
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.range(1)), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_SegmentPoses)->Args({4, 6000})->Args({10, 6000})->Args({4, 60000})->Unit(benchmark::kMillisecond);

void BM_JointCentreScore(benchmark::State& state) {
  const Chain& c = MakeChain(4, static_cast<int>(state.range(0)));
  const fbm::SegmentPoses parent = fbm::ComputeSegmentPoses(fbm::SegmentPosesOptions{}, c.capture.points, c.model.groups[1].markers, 0);
  const fbm::SegmentPoses child = fbm::ComputeSegmentPoses(fbm::SegmentPosesOptions{}, c.capture.points, c.model.groups[2].markers, 0);
  fbm::JointCentreOptions o;
  o.compute_covariance = state.range(1) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(fbm::FitJointCentreScore(o, parent, child).rms_gap_mm);
  state.counters["frames"] = static_cast<double>(state.range(0));
  state.counters["covariance"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_JointCentreScore)->Args({6000, 1})->Args({6000, 0})->Args({60000, 1})->Unit(benchmark::kMillisecond);

void BM_FitModelJoints(benchmark::State& state) {
  const Chain& c = MakeChain(4, static_cast<int>(state.range(0)));
  fbm::ModelJointsOptions o;
  o.num_threads = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(fbm::FitModelJoints(o, c.capture.points, c.model).flagged_groups.size());
  state.counters["groups"] = 10;
  state.counters["frames"] = static_cast<double>(state.range(0));
  state.counters["threads"] = static_cast<double>(state.range(1));
}
BENCHMARK(BM_FitModelJoints)->Args({6000, 2})->Args({6000, 1})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
