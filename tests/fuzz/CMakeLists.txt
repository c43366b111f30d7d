# Fuzz targets: one LLVMFuzzerTestOneInput per reader (fuzz_<name>.cc).
#  - Every build replays the committed inputs of each target (tests/data/fuzz/<name>/: crashes,
#    hangs and leaks found once, minimised, plus small seeds) through the same function, label
#    fuzz-regression.
#  - With clang and FBM_BUILD_FUZZERS=ON (the sanitizer tree ./fbm.sh test builds) each is also a
#    libFuzzer binary with ASan and UBSan, and a smoke run of FBM_FUZZ_SECONDS per target from a
#    fixed seed is a test, label fuzz (tests/fuzz/smoke.sh builds the corpus at run time).
set(FBM_FUZZ_SECONDS 20 CACHE STRING "Length of each fuzz target's smoke run (s)")
set(_fuzz_c3d_deps fbm_io)
set(_fuzz_trc_deps fbm_io)
set(_fuzz_tsv_deps fbm_io)
set(_fuzz_model_json_deps fbm_io)
set(_fuzz_truth_json_deps fbm_io)
set(_fuzz_body_json_deps fbm_synth)
set(_fuzz_values_csv_deps fbm_gmm fbm_io)
set(_fuzz_infer_deps fbm_structure fbm_io)
foreach(t c3d trc tsv model_json truth_json body_json values_csv infer)
  add_executable(fuzz_replay_${t} fuzz_${t}.cc replay_main.cc)
  target_include_directories(fuzz_replay_${t} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_replay_${t} PRIVATE ${_fuzz_${t}_deps})
  add_test(NAME ${FBM_TEST_PREFIX}fuzz_regression.${t}
           COMMAND fuzz_replay_${t} ${PROJECT_SOURCE_DIR}/tests/data/fuzz/${t})
  set_tests_properties(${FBM_TEST_PREFIX}fuzz_regression.${t} PROPERTIES LABELS "fuzz-regression")
  if(FBM_BUILD_FUZZERS)
    add_executable(fuzz_${t} fuzz_${t}.cc)
    target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(fuzz_${t} PRIVATE ${_fuzz_${t}_deps})
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz.${t}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/smoke.sh $<TARGET_FILE:fuzz_${t}> ${t} ${FBM_FUZZ_SECONDS}
                     $<TARGET_FILE:fbm> ${PROJECT_SOURCE_DIR})
    set_tests_properties(fuzz.${t} PROPERTIES LABELS "fuzz" TIMEOUT 600)
  endif()
endforeach()
