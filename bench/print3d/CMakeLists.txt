# print3d/ benchmarks (build/bin/bench_*): the printable solid of a scene.
add_executable(bench_print3d bench_print3d.cpp)
target_link_libraries(bench_print3d PRIVATE papercraft::print3d papercraft::fab benchmark::benchmark
  papercraft::warnings)
target_compile_definitions(bench_print3d PRIVATE PAPERCRAFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_print3d PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
