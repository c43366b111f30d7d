cmake_minimum_required(VERSION 3.25)
project(fbm VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FBM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FBM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FBM_BUILD_EXPERIMENTS "Build the fbm command line and experiment drivers" ON)
option(FBM_BUILD_EXPERIMENT_DRIVERS "With FBM_BUILD_EXPERIMENTS: the experiment drivers too, not only fbm" ON)
set(FBM_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address;undefined")
option(FBM_BUILD_FUZZERS "Build the libFuzzer targets (clang only; tests/fuzz)" OFF)
set(FBM_TEST_PREFIX "" CACHE STRING "Prefix of every test name (the sanitizer tree's tests read sanitize.*)")
set(FBM_SANITIZER_TREE "" CACHE PATH
    "A second build tree (clang, sanitizers, fuzzers) whose tests this tree's ctest runs as well")
set(FBM_DEFAULT_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data/real"
    CACHE PATH "Real recordings used when FBM_DATA_DIR is not set")

# All versioned dependencies in one place (Debian 12 packages).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Boost.Math (header-only): distributions and special functions
if(FBM_BUILD_EXPERIMENTS)
  find_package(CLI11 2.1 REQUIRED)
endif()
if(FBM_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED)
  enable_testing()
endif()
if(FBM_BUILD_BENCHMARKS)
  find_package(benchmark 1.7 REQUIRED)
endif()

include(cmake/FbmHelpers.cmake)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  # GCC 12 reports false -Wrestrict positives inside std::string concatenation (GCC bug 105651).
  add_compile_options(-Wno-restrict)
endif()
if(FBM_SANITIZE)
  string(REPLACE ";" "," _fbm_san "${FBM_SANITIZE}")
  add_compile_options(-fsanitize=${_fbm_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  if(FBM_SANITIZE MATCHES "address" AND FBM_SANITIZE MATCHES "undefined")
    # UBSan's object-size check is a subset of what ASan checks (accesses beyond an object) and
    # costs a fifth of the sanitizer tree's compile time (clang 14, Eigen- and Ceres-heavy files).
    add_compile_options(-fno-sanitize=object-size)
  endif()
  add_link_options(-fsanitize=${_fbm_san})
  if(FBM_SANITIZE MATCHES "address")
    # Eigen 3.4 stops trusting glibc's 16-byte malloc alignment under AddressSanitizer and
    # switches to its own aligned allocator, while the system libceres was built without ASan:
    # Eigen objects allocated inside Ceres and freed in our code (ceres::GradientChecker's
    # ProbeResults) would then be freed by the wrong routine. Keep the system library's ABI.
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()

if(FBM_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "FBM_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation everywhere; only the fuzz binaries link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(FBM_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  add_compile_options(-gline-tables-only)  # file and line in sanitizer reports, at little cost
endif()

add_subdirectory(lib)
add_subdirectory(synth)
if(FBM_BUILD_EXPERIMENTS)
  add_subdirectory(experiments)
endif()
if(FBM_BUILD_TESTS OR FBM_BUILD_BENCHMARKS)
  add_subdirectory(tests)
endif()
if(FBM_BUILD_TESTS AND FBM_SANITIZER_TREE)
  # ctest reads this file when it runs: the sanitizer tree's tests join this tree's (one run, one
  # count), or one skipped test says why there are none.
  file(WRITE ${PROJECT_BINARY_DIR}/sanitizer_tree.cmake
"if(EXISTS \"${FBM_SANITIZER_TREE}/CTestTestfile.cmake\")
  subdirs(\"${FBM_SANITIZER_TREE}\")
else()
  add_test(sanitize.absent /bin/sh -c \"echo 'no sanitizer tree at ${FBM_SANITIZER_TREE}: clang is absent (./fbm.sh test installs it)'; exit 77\")
  set_tests_properties(sanitize.absent PROPERTIES SKIP_RETURN_CODE 77 LABELS \"sanitize;fuzz\")
endif()
")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${PROJECT_BINARY_DIR}/sanitizer_tree.cmake)
endif()
