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
set(FBM_SANITIZE "" CACHE STRING "Sanitizers to enable, e.g. address;undefined")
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
  add_link_options(-fsanitize=${_fbm_san})
  if(FBM_SANITIZE MATCHES "address")
    # Eigen 3.4 stops trusting glibc's 16-byte malloc alignment under AddressSanitizer and
    # switches to its own aligned allocator, while the system libceres was built without ASan:
    # Eigen objects allocated inside Ceres and freed in our code (ceres::GradientChecker's
    # ProbeResults) would then be freed by the wrong routine. Keep the system library's ABI.
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()

add_subdirectory(lib)
add_subdirectory(synth)
if(FBM_BUILD_EXPERIMENTS)
  add_subdirectory(experiments)
endif()
if(FBM_BUILD_TESTS OR FBM_BUILD_BENCHMARKS)
  add_subdirectory(tests)
endif()
