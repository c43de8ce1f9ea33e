# experiments/: drivers of studies built on the libraries: sweeps of the support search over the
# loaded scene (fab; with the shell check of check/physics.hpp), the calibration report and the synthetic-data generator (sim). Cairo stays
# inside this module's .cpp files; its public headers expose std, sim and fab types only.
papercraft_add_module(experiments
  SOURCES
    src/calibration_report.cpp
    src/plot.cpp
    src/sweep.cpp
    src/synthetic_cantilever.cpp
  PUBLIC_DEPS papercraft::check papercraft::fab papercraft::sim papercraft::common
  PRIVATE_DEPS PkgConfig::CAIRO)

# Generator of the SYNTHETIC files in data/measurements/ (see data/measurements/README.md).
add_executable(papercraft-synthesize-cantilever tools/synthesize_cantilever.cpp)
target_link_libraries(papercraft-synthesize-cantilever PRIVATE
  papercraft::experiments papercraft::warnings)
set_target_properties(papercraft-synthesize-cantilever PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# One run of the support study (docs/verify.md, "Study"); scripts/support-study runs them all.
add_executable(papercraft-support-study tools/support_study.cpp)
target_link_libraries(papercraft-support-study PRIVATE
  papercraft::experiments papercraft::check papercraft::fab papercraft::warnings)
set_target_properties(papercraft-support-study PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
