# Small helpers so that each module's CMakeLists.txt stays a list of files.

# fbm_add_library(NAME SOURCES a.cc b.cc DEPS other_targets)
function(fbm_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR}/lib ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  target_compile_definitions(${name} PUBLIC FBM_VERSION="${PROJECT_VERSION}")
endfunction()

# fbm_add_test(NAME SOURCES a_test.cc DEPS libs [SANITIZE_FILTER -A.*:B.c]): one GoogleTest binary,
# tests discovered by CTest. SANITIZE_FILTER (a gtest filter) leaves tests out of the sanitizer
# tree: tests that run whole sweeps of the fbm binary, whose code the other tests already cover
# under the sanitizers, and that would cost minutes of CI there.
function(fbm_add_test name)
  cmake_parse_arguments(ARG "" "SANITIZE_FILTER" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} fbm_test_support GTest::gtest GTest::gmock GTest::gtest_main)
  set(labels unit)
  if(FBM_SANITIZE)
    set(labels sanitize)
  endif()
  set(filter "")
  if(FBM_SANITIZE AND ARG_SANITIZE_FILTER)
    set(filter TEST_FILTER "${ARG_SANITIZE_FILTER}")
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 TEST_PREFIX "${FBM_TEST_PREFIX}" ${filter} PROPERTIES LABELS "${labels}")
endfunction()

# fbm_add_benchmark(NAME SOURCES a_benchmark.cc DEPS libs)
function(fbm_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark)
endfunction()
