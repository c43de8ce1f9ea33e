# libFuzzer targets (docs/reliability.md), built only with PAPERCRAFT_FUZZ=ON by clang; scripts/fuzz
# builds and runs them. The libraries they read through are instrumented here.
papercraft_fuzz_instrument(papercraft_common papercraft_model papercraft_sim)

add_custom_target(papercraft_fuzz_targets)

# papercraft_add_fuzz_target(NAME SOURCES ... LIBS ... [DEFINITIONS ...])
function(papercraft_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;DEFINITIONS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} papercraft::warnings)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${PAPERCRAFT_FUZZ_SANITIZERS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${PAPERCRAFT_FUZZ_SANITIZERS})
  target_compile_definitions(${name} PRIVATE PAPERCRAFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ${ARG_DEFINITIONS})
  add_dependencies(papercraft_fuzz_targets ${name})
endfunction()

papercraft_add_fuzz_target(fuzz_scene SOURCES fuzz_scene.cpp LIBS papercraft::model)
papercraft_add_fuzz_target(fuzz_session SOURCES fuzz_session.cpp LIBS papercraft::model)
papercraft_add_fuzz_target(fuzz_obj SOURCES fuzz_mesh.cpp LIBS papercraft::model
  DEFINITIONS PAPERCRAFT_FUZZ_MESH_FORMAT=Obj)
papercraft_add_fuzz_target(fuzz_off SOURCES fuzz_mesh.cpp LIBS papercraft::model
  DEFINITIONS PAPERCRAFT_FUZZ_MESH_FORMAT=Off)
papercraft_add_fuzz_target(fuzz_ply SOURCES fuzz_mesh.cpp LIBS papercraft::model
  DEFINITIONS PAPERCRAFT_FUZZ_MESH_FORMAT=Ply)
papercraft_add_fuzz_target(fuzz_stl SOURCES fuzz_mesh.cpp LIBS papercraft::model
  DEFINITIONS PAPERCRAFT_FUZZ_MESH_FORMAT=Stl)
papercraft_add_fuzz_target(fuzz_fold SOURCES fuzz_fold.cpp LIBS papercraft::model)
papercraft_add_fuzz_target(fuzz_calibration_csv SOURCES fuzz_calibration_csv.cpp LIBS papercraft::sim)
papercraft_add_fuzz_target(fuzz_paper_type SOURCES fuzz_paper_type.cpp LIBS papercraft::sim)
papercraft_add_fuzz_target(fuzz_kernel SOURCES fuzz_kernel.cpp LIBS papercraft::model)
