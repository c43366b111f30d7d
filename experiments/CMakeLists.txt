# The command line, as two programs (experiments/fbm/main.cc): fbm-full has every command; fbm
# has those that do not fit joint centres, so that it starts without mapping Ceres's shared
# libraries, and runs fbm-full (beside it) for the others.
add_library(fbm_commands OBJECT fbm/info_command.cc fbm/convert_command.cc fbm/infer_command.cc fbm/infer_options.cc fbm/synth_command.cc
            fbm/score_command.cc fbm/gmm_command.cc fbm/sweep_command.cc fbm/sweep_spec.cc fbm/sweep_merge.cc fbm/progress.cc)
target_link_libraries(fbm_commands PUBLIC fbm_io fbm_structure fbm_synth CLI11::CLI11)
add_executable(fbm fbm/main.cc)
target_link_libraries(fbm PRIVATE fbm_commands)
target_compile_definitions(fbm PRIVATE FBM_ALL_COMMANDS=0)
add_executable(fbm-full fbm/main.cc fbm/demo_command.cc fbm/joints_command.cc fbm/view_command.cc fbm/view_page.cc fbm/view_assets.cc
               fbm/fill_command.cc fbm/check_command.cc)
target_link_libraries(fbm-full PRIVATE fbm_commands fbm_joints fbm_signal)
target_compile_definitions(fbm-full PRIVATE FBM_ALL_COMMANDS=1)
set_target_properties(fbm fbm-full PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Building fbm builds fbm-full: one needs the other.
add_dependencies(fbm fbm-full)
# fbm view's page: the template and viewer (experiments/fbm/view/) and three.js from npm
# (node_modules, installed by ./fbm.sh from the committed package-lock.json) are embedded into
# the binary; without three.js fbm view says so and exits with 2.
set(FBM_VIEW_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fbm/view)
set(FBM_THREE_DIR ${FBM_VIEW_DIR}/node_modules/three)
set(view_files ${FBM_VIEW_DIR}/viewer.html ${FBM_VIEW_DIR}/viewer.js)
set(view_defs FBM_VIEW_PAGE_HTML="${FBM_VIEW_DIR}/viewer.html" FBM_VIEW_VIEWER_JS="${FBM_VIEW_DIR}/viewer.js")
set(three_files ${FBM_THREE_DIR}/build/three.core.js ${FBM_THREE_DIR}/build/three.module.js
                ${FBM_THREE_DIR}/examples/jsm/controls/OrbitControls.js)
set(three_found 1)
foreach(f ${three_files} ${FBM_THREE_DIR}/package.json)
  if(NOT EXISTS ${f})
    set(three_found 0)
  endif()
endforeach()
if(three_found)
  file(READ ${FBM_THREE_DIR}/package.json three_package)
  string(JSON three_version GET "${three_package}" version)
  message(STATUS "fbm view: three.js ${three_version} from ${FBM_THREE_DIR}")
  list(APPEND view_files ${three_files})
  list(APPEND view_defs FBM_VIEW_HAS_THREE=1 FBM_VIEW_THREE_CORE_JS="${FBM_THREE_DIR}/build/three.core.js"
       FBM_VIEW_THREE_MODULE_JS="${FBM_THREE_DIR}/build/three.module.js"
       FBM_VIEW_ORBIT_CONTROLS_JS="${FBM_THREE_DIR}/examples/jsm/controls/OrbitControls.js"
       FBM_VIEW_THREE_VERSION="${three_version}")
else()
  message(STATUS "fbm view: no three.js in ${FBM_THREE_DIR} (npm ci --prefix experiments/fbm/view); fbm view will refuse")
  list(APPEND view_defs FBM_VIEW_HAS_THREE=0)
endif()
set_source_files_properties(fbm/view_assets.cc PROPERTIES OBJECT_DEPENDS "${view_files}" COMPILE_DEFINITIONS "${view_defs}")

# The source revision `fbm sweep` records in every line: regenerated at each build.
add_custom_target(fbm_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${PROJECT_BINARY_DIR}/generated/fbm_revision.h
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteRevision.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/fbm_revision.h)
add_dependencies(fbm_commands fbm_revision)
target_include_directories(fbm_commands PRIVATE ${PROJECT_BINARY_DIR}/generated)

# The sanitizer tree needs only the command line (its tests run it).
if(NOT FBM_BUILD_EXPERIMENT_DRIVERS)
  return()
endif()

# Experiments: one driver per figure or sweep, using only the public API. Each records the
# source revision at the start of the run (git describe --dirty) in its run.json.
add_library(fbm_experiment_support STATIC common/experiment_support.cc)
target_include_directories(fbm_experiment_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fbm_experiment_support PUBLIC fbm_stats)

add_executable(fbm_exp01_gmm_selection 01_gmm_selection/main.cc)
target_link_libraries(fbm_exp01_gmm_selection PRIVATE fbm_gmm fbm_io fbm_experiment_support CLI11::CLI11)
target_compile_definitions(fbm_exp01_gmm_selection PRIVATE FBM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(fbm_exp01_gmm_selection PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(fbm_exp02_joint_centres 02_joint_centres/main.cc)
target_link_libraries(fbm_exp02_joint_centres PRIVATE fbm_joints fbm_structure fbm_synth fbm_io fbm_experiment_support CLI11::CLI11)
target_compile_definitions(fbm_exp02_joint_centres PRIVATE FBM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(fbm_exp02_joint_centres PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(fbm_exp03_selector_pipeline 03_selector_pipeline/main.cc)
target_link_libraries(fbm_exp03_selector_pipeline PRIVATE fbm_structure fbm_synth fbm_io fbm_experiment_support CLI11::CLI11)
target_compile_definitions(fbm_exp03_selector_pipeline PRIVATE FBM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(fbm_exp03_selector_pipeline PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(fbm_exp07_artefact_check 07_artefact_check/main.cc)
target_link_libraries(fbm_exp07_artefact_check PRIVATE fbm_signal fbm_structure fbm_synth fbm_io fbm_experiment_support CLI11::CLI11)
target_compile_definitions(fbm_exp07_artefact_check PRIVATE FBM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(fbm_exp07_artefact_check PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(fbm_exp04_method_comparison 04_method_comparison/main.cc)
target_link_libraries(fbm_exp04_method_comparison PRIVATE fbm_structure fbm_synth fbm_io fbm_experiment_support CLI11::CLI11)
target_compile_definitions(fbm_exp04_method_comparison PRIVATE FBM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(fbm_exp04_method_comparison PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
