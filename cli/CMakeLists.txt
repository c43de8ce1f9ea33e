# The `papercraft` program: thin subcommands over the libraries' entry points. CLI11 is slow to
# compile, so it stays in main.cpp alone; each command family lives in its own file and takes a
# plain options struct.
add_executable(papercraft
  src/main.cpp
  src/scene_commands.cpp
  src/gesture_commands.cpp
  src/mesh_commands.cpp
  src/calibrate_command.cpp
  src/fab_commands.cpp
  src/unfold_command.cpp
  src/booklet_command.cpp
  src/simulate_command.cpp
  src/verify_command.cpp
  src/print3d_command.cpp
  src/scan_command.cpp)
target_link_libraries(papercraft PRIVATE
  papercraft::model papercraft::viz papercraft::sim papercraft::fab papercraft::check papercraft::print3d papercraft::scan
  papercraft::experiments papercraft::common papercraft::warnings
  CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(papercraft PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
