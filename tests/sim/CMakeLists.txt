# tests/sim/: tests of sim/. The analytic models against docs/references.md values, the paper-type and
# CSV loaders' error paths, the calibration (synthetic data with known E) and its report, the
# `papercraft calibrate` command end to end, and the shell/solid FEM in fem/ (white-box tests that
# include sim/src/fem, internal; the CalculiX cross-checks are labelled slow).
set(PAPERCRAFT_FEM_INTERNAL ${PROJECT_SOURCE_DIR}/sim/src/fem)
function(papercraft_fem_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LABELS" ${ARGN})
  papercraft_add_gtest(${name} SOURCES ${ARG_SOURCES} LIBS papercraft::sim LABELS ${ARG_LABELS})
  target_include_directories(${name} PRIVATE ${PAPERCRAFT_FEM_INTERNAL} ${CMAKE_CURRENT_SOURCE_DIR}/fem)
endfunction()

papercraft_add_gtest(sim_elastica SOURCES test_elastica.cpp LIBS papercraft::sim LABELS unit)
papercraft_add_gtest(sim_cantilever_column SOURCES test_cantilever_column.cpp
  LIBS papercraft::sim LABELS unit)
papercraft_add_gtest(sim_paper_type SOURCES test_paper_type.cpp LIBS papercraft::sim LABELS unit)
papercraft_add_gtest(sim_measurements SOURCES test_measurements.cpp LIBS papercraft::sim
  LABELS unit)
papercraft_add_gtest(sim_calibration SOURCES test_calibration.cpp
  LIBS papercraft::sim nlohmann_json::nlohmann_json
  LABELS unit)
# The calibration report (experiments/, Cairo plots) and the synthetic data files.
papercraft_add_gtest(sim_calibration_report SOURCES test_calibration_report.cpp
  LIBS papercraft::experiments papercraft::sim nlohmann_json::nlohmann_json
  LABELS unit)
# The `papercraft calibrate` command end to end (runs build-dir/bin/papercraft).
papercraft_add_gtest(sim_calibrate_cli SOURCES test_calibrate_cli.cpp LABELS integration)
if(TARGET papercraft)
  add_dependencies(sim_calibrate_cli papercraft)
endif()

papercraft_fem_test(sim_fem_element SOURCES fem/test_fem_element.cpp LABELS unit)
papercraft_fem_test(sim_fem_plates SOURCES fem/test_fem_plates.cpp LABELS unit)
papercraft_fem_test(sim_fem_shells SOURCES fem/test_fem_shells.cpp LABELS unit)
papercraft_fem_test(sim_fem_meshing SOURCES fem/test_fem_meshing.cpp LABELS unit)
papercraft_fem_test(sim_fem_calculix_io SOURCES fem/test_fem_calculix_io.cpp LABELS unit)
papercraft_fem_test(sim_fem_calculix SOURCES fem/test_fem_calculix.cpp LABELS slow)
papercraft_fem_test(sim_fem_nonlinear SOURCES fem/test_fem_nonlinear.cpp LABELS unit)
papercraft_fem_test(sim_fem_buckling SOURCES fem/test_fem_buckling.cpp LABELS unit)
papercraft_fem_test(sim_fem_errors SOURCES fem/test_fem_errors.cpp LABELS unit)
papercraft_fem_test(sim_fem_solid SOURCES fem/test_fem_solid.cpp LABELS unit)
papercraft_fem_test(sim_fem_ties SOURCES fem/test_fem_ties.cpp LABELS unit)
papercraft_fem_test(sim_fem_orthotropic SOURCES fem/test_fem_orthotropic.cpp LABELS unit)
