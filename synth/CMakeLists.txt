# synth/: synthetic articulated bodies with ground truth (depends on fbm_core and fbm_io only).
fbm_add_library(fbm_synth
  SOURCES fbm/synth/rigid_chain.cc fbm/synth/body.cc fbm/synth/kinematics.cc fbm/synth/motion.cc
          fbm/synth/synthesize.cc
  DEPS fbm_core fbm_io)
target_include_directories(fbm_synth PUBLIC ${PROJECT_SOURCE_DIR}/synth)
