// Speed of the joint stage: segment poses, one SCoRE fit, and the whole `fbm joints` work
// (poses, all pair fits, the link fits) on a rigid chain of 10 segments (0.5 mm noise, 100 Hz),
// generated once from a fixed seed.
#include <benchmark/benchmark.h>

#include <chrono>
#include <map>
#include <random>
#include <vector>

#include "fbm/joints/model_joints.h"
#include "fbm/stats/rigid_fit.h"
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

// The nearest rotation to 4096 cross-covariances of noisy fits (3 to 8 markers, 2 mm noise on
// a 200 mm cube; every tenth mirrored), by Arg 0: NearestRotationBySvd, 1: NearestRotation.
// "ratio" is the SVD's time over this one's, both timed in each run.
void BM_NearestRotation(benchmark::State& state) {
  static const std::vector<Eigen::Matrix3d> m = [] {
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-100.0, 100.0);
    std::normal_distribution<double> g(0.0, 1.0), noise(0.0, 2.0);
    std::vector<Eigen::Matrix3d> out;
    for (int k = 0; k < 4096; ++k) {
      Eigen::Matrix3Xd a(3, 3 + k % 6);
      for (Eigen::Index i = 0; i < a.cols(); ++i) a.col(i) = Eigen::Vector3d(u(rng), u(rng), u(rng));
      const Eigen::Matrix3d r = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
      Eigen::Matrix3Xd b = r * a;
      for (Eigen::Index i = 0; i < b.cols(); ++i) b.col(i) += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      if (k % 10 == 0) b.row(0) *= -1.0;
      const Eigen::Matrix3Xd a0 = a.colwise() - a.rowwise().mean(), b0 = b.colwise() - b.rowwise().mean();
      out.push_back(b0 * a0.transpose());
    }
    return out;
  }();
  const auto time = [&](auto&& f) {
    const auto start = std::chrono::steady_clock::now();
    double sum = 0;
    for (const Eigen::Matrix3d& x : m) sum += f(x)(0, 0);
    benchmark::DoNotOptimize(sum);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  double svd_s = 0, polar_s = 0;
  for (auto _ : state) {
    const double svd = time(fbm::NearestRotationBySvd), polar = time(fbm::NearestRotation);
    svd_s += svd;
    polar_s += polar;
    state.SetIterationTime(state.range(0) == 0 ? svd : polar);
  }
  state.counters["ns_per_matrix"] = 1e9 * (state.range(0) == 0 ? svd_s : polar_s) / (static_cast<double>(state.iterations()) * 4096.0);
  state.counters["ratio"] = svd_s / polar_s;
}
BENCHMARK(BM_NearestRotation)->ArgName("polar")->Arg(0)->Arg(1)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
