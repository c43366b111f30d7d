add_executable(fbm fbm/main.cc fbm/info_command.cc fbm/convert_command.cc fbm/demo_command.cc fbm/infer_command.cc fbm/synth_command.cc fbm/score_command.cc)
target_link_libraries(fbm PRIVATE fbm_io fbm_structure fbm_synth CLI11::CLI11)
set_target_properties(fbm PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
