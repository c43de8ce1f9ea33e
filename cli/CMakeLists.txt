# The `papercraft` program: thin subcommands over the libraries. CLI11 is slow to compile, so it
# stays in main.cpp alone; each command lives in its own file and takes a plain options struct.
add_executable(papercraft
  src/main.cpp
  src/scene_commands.cpp
  src/gesture_commands.cpp  # gestures (issue 3)
  # --- mesh commands (issue 3) ---
  src/mesh_commands.cpp
  # --- end mesh commands ---
  # --- sim commands (issue 4) ---
  src/calibrate_command.cpp
  # --- end sim commands ---
  # --- fab commands (issue 5) ---
  src/fab_commands.cpp
  # --- end fab commands ---
  # --- unfold command (issue 6) ---
  src/unfold_command.cpp
  # --- end unfold command ---
  # --- simulate command (issue 7) ---
  src/simulate_command.cpp
  # --- end simulate command ---
)
target_link_libraries(papercraft PRIVATE
  papercraft::model papercraft::viz papercraft::sim papercraft::fab papercraft::check papercraft::experiments papercraft::common
  papercraft::warnings
  CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(papercraft PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
