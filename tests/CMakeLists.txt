if(FBM_BUILD_TESTS)
  include(GoogleTest)
  add_library(fbm_test_support STATIC support/test_data.cc)
  target_include_directories(fbm_test_support PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(fbm_test_support PUBLIC fbm_io GTest::gtest)

  fbm_add_test(core_test
    SOURCES core/trajectories_test.cc core/parameter_set_test.cc core/units_test.cc core/gaps_test.cc core/vector_math_test.cc core/parallel_test.cc core/sort_doubles_test.cc core/spanning_tree_test.cc
    DEPS fbm_core)
  # It compares inline exp code with the library's kernels, which are built without FMA.
  set_source_files_properties(core/vector_math_test.cc PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
  fbm_add_test(io_test
    SOURCES io/binary_test.cc io/c3d_roundtrip_test.cc io/c3d_real_files_test.cc io/c3d_malformed_test.cc
            io/trc_test.cc io/tsv_test.cc io/csv_test.cc io/file_test.cc io/model_io_test.cc io/label_map_test.cc
            io/hostile_input_test.cc
    DEPS fbm_io)
  fbm_add_test(stats_test
    SOURCES stats/quantile_test.cc stats/streaming_tails_test.cc stats/pairwise_ranges_test.cc stats/partition_metrics_test.cc stats/marker_noise_test.cc stats/rigid_fit_test.cc stats/sphere_fit_test.cc
            stats/confidence_intervals_test.cc
    DEPS fbm_stats fbm_synth)
  target_compile_definitions(stats_test PRIVATE FBM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The sanitizer tree leaves out the numerical-agreement tests that take 15-110 s each under
  # ASan (the same code runs there in the other tests): 2.5 min of the CI's 30.
  fbm_add_test(gmm_test SOURCES gmm/em_test.cc gmm/em_kernels_test.cc gmm/threshold_test.cc gmm/figueiredo_jain_test.cc DEPS fbm_gmm
               SANITIZE_FILTER "-Em.BinnedFitsMatchRawFits:Em.SquaremReachesPlainEmsFixedPoint:FigueiredoJain.BinnedTwoDimensionalFitsRecoverWellSeparatedComponents:MixtureFit.BicChoosesTheTrueNumberWhenSeparated")
  fbm_add_test(structure_test
    SOURCES structure/tdcb_test.cc structure/sibling_clusters_test.cc structure/parent_votes_test.cc
            structure/pipeline_test.cc structure/score_test.cc
            structure/auto_inference_test.cc structure/vertical_test.cc
            structure/paper_method_test.cc structure/joint_residual_test.cc structure/rigid_parts_test.cc
            structure/rotation_invariance_test.cc structure/floor_points_test.cc
    DEPS fbm_structure fbm_synth fbm_io SANITIZE_FILTER "-RotationInvariance.SameGroupsAndTreeInAnyOrientation:AutoInferenceProperty.*:AutoInference.SmallChainsAreRecoveredExactly")
  target_compile_definitions(structure_test PRIVATE FBM_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  fbm_add_test(synth_test
    SOURCES synth/rigid_chain_test.cc synth/body_test.cc synth/kinematics_test.cc synth/synthesize_test.cc
    DEPS fbm_synth fbm_stats)
  fbm_add_test(joints_test
    SOURCES joints/segment_poses_test.cc joints/joint_centre_test.cc joints/model_joints_test.cc
            joints/real_hip_test.cc
    DEPS fbm_joints fbm_synth)
  fbm_add_test(signal_test SOURCES signal/gap_fill_test.cc signal/artefact_check_test.cc DEPS fbm_signal fbm_synth)
  if(FBM_BUILD_EXPERIMENTS)
    fbm_add_test(cli_test SOURCES cli/cli_test.cc cli/hostile_input_matrix_test.cc cli/sweep_test.cc cli/view_test.cc cli/fill_test.cc cli/check_test.cc DEPS fbm_io fbm_synth
                 SANITIZE_FILTER "-SweepTest.SameTableWholeWithJobsInShardsAndResumed:SweepTest.ALineIsWhatTheCommandLineGives:SweepTest.PairedTableHolmIsNoSmallerThanTheRawP:CliProgress.QuietWithoutATerminal:CliView.DemoSizedPageIsWellUnder10Mb")
    target_compile_definitions(cli_test PRIVATE FBM_BINARY="$<TARGET_FILE:fbm>" FBM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    add_dependencies(cli_test fbm)
    # The smoke sweep on a one-node Slurm it starts and stops itself (label slurm; skipped, exit 77,
    # without Slurm). Only in the main tree: the sanitizer tree's fbm runs the same code.
    if(FBM_TEST_PREFIX STREQUAL "")
      add_test(NAME slurm_sweep COMMAND bash ${PROJECT_SOURCE_DIR}/tests/slurm/slurm_sweep_test.sh $<TARGET_FILE:fbm> ${PROJECT_SOURCE_DIR})
      set_tests_properties(slurm_sweep PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 600)
      # fbm view's pages in Debian's chromium, headless, through playwright-core (label browser;
      # skipped, exit 77, without node, playwright-core or chromium).
      add_test(NAME view_browser COMMAND bash ${PROJECT_SOURCE_DIR}/tests/view/view_browser_test.sh $<TARGET_FILE:fbm> ${PROJECT_SOURCE_DIR})
      set_tests_properties(view_browser PROPERTIES LABELS browser SKIP_RETURN_CODE 77 TIMEOUT 600)
    endif()
  endif()
  add_subdirectory(fuzz)
endif()
if(FBM_BUILD_BENCHMARKS)
  fbm_add_benchmark(io_benchmark SOURCES benchmarks/io_benchmark.cc DEPS fbm_io)
  fbm_add_benchmark(gmm_benchmark SOURCES benchmarks/gmm_benchmark.cc DEPS fbm_structure)
  fbm_add_benchmark(infer_benchmark SOURCES benchmarks/infer_benchmark.cc benchmarks/bare_pass.cc DEPS fbm_structure fbm_synth)
  # The bare pass's min/max reductions vectorise only as MIN/MAX: no traps, no NaN (its captures
  # are complete), no signed zeros.
  set_source_files_properties(benchmarks/bare_pass.cc PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffinite-math-only;-fno-signed-zeros")
  fbm_add_benchmark(joints_benchmark SOURCES benchmarks/joints_benchmark.cc DEPS fbm_joints fbm_synth)
endif()
