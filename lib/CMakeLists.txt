fbm_add_library(fbm_core
  SOURCES fbm/core/error.cc fbm/core/units.cc fbm/core/trajectories.cc fbm/core/parameter_set.cc
          fbm/core/capture.cc fbm/core/data_dir.cc fbm/core/gaps.cc fbm/core/fbm_model.cc fbm/core/reference_structure.cc
          fbm/core/parallel.cc fbm/core/spanning_tree.cc
          fbm/core/vector_math.cc fbm/core/sort_doubles.cc
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(fbm_core PRIVATE FBM_DEFAULT_DATA_DIR="${FBM_DEFAULT_DATA_DIR}")
# Comparisons that may not raise floating-point exceptions can become vector blends: without this
# the branch-free exp loops stay scalar. It changes no value.
# fp-contract=off: no FMA in the AVX2 builds either, so values are the same on every CPU.
set_source_files_properties(fbm/core/vector_math.cc fbm/stats/internal/pair_kernels.cc fbm/stats/internal/rank_counts.cc fbm/stats/pairwise_ranges.cc fbm/stats/streaming_tails.cc
                            fbm/gmm/internal/em_kernels.cc fbm/structure/vertical.cc PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=off")
# The square roots of the sphere fit and of the floor search's caps are of sums of squares:
# without errno to set they vectorise.
set_source_files_properties(fbm/stats/internal/sphere_kernels.cc fbm/structure/internal/floor_points.cc PROPERTIES COMPILE_OPTIONS
                            "-fno-trapping-math;-ffp-contract=off;-fno-math-errno")

fbm_add_library(fbm_io
  SOURCES fbm/io/file.cc fbm/io/internal/binary.cc fbm/io/c3d_reader.cc
          fbm/io/c3d_writer.cc fbm/io/trc.cc fbm/io/tsv.cc fbm/io/csv_writer.cc
          fbm/io/internal/text.cc fbm/io/internal/json_text.cc fbm/io/values_csv.cc fbm/io/capture_io.cc fbm/io/model_io.cc fbm/io/truth_io.cc fbm/io/label_map.cc
  DEPS fbm_core nlohmann_json::nlohmann_json)

fbm_add_library(fbm_stats
  SOURCES fbm/stats/quantile.cc fbm/stats/internal/rank_counts.cc fbm/stats/internal/counted_selection.cc fbm/stats/streaming_tails.cc fbm/stats/internal/pair_kernels.cc fbm/stats/pairwise_ranges.cc fbm/stats/partition_metrics.cc fbm/stats/marker_noise.cc fbm/stats/rigid_fit.cc fbm/stats/sphere_fit.cc fbm/stats/internal/sphere_kernels.cc
          fbm/stats/confidence_intervals.cc fbm/stats/hypothesis_tests.cc
  DEPS fbm_core Threads::Threads Boost::headers)

fbm_add_library(fbm_gmm
  SOURCES fbm/gmm/gaussian_mixture.cc fbm/gmm/em.cc fbm/gmm/internal/em_kernels.cc fbm/gmm/mixture_fit.cc fbm/gmm/threshold.cc fbm/gmm/figueiredo_jain.cc
          fbm/gmm/equal_count_bins.cc
  DEPS fbm_stats)

fbm_add_library(fbm_structure
  SOURCES fbm/structure/tdcb.cc fbm/structure/sibling_clusters.cc fbm/structure/parent_votes.cc
          fbm/structure/pipeline.cc fbm/structure/score.cc fbm/structure/range_threshold.cc
          fbm/structure/auto_inference.cc fbm/structure/vertical.cc fbm/structure/internal/floor_points.cc
          fbm/structure/joint_residual.cc fbm/structure/rigid_parts.cc
  DEPS fbm_gmm fbm_stats Boost::headers)

fbm_add_library(fbm_joints
  SOURCES fbm/joints/segment_poses.cc fbm/joints/joint_centre.cc fbm/joints/model_joints.cc
  DEPS fbm_structure Ceres::ceres)

fbm_add_library(fbm_signal
  SOURCES fbm/signal/gap_fill.cc fbm/signal/artefact_check.cc
  DEPS fbm_joints)
