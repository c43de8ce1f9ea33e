# check/ benchmarks (build/bin/bench_*): the verification of a supported scene as built.
add_executable(bench_verify bench_verify.cpp)
target_link_libraries(bench_verify PRIVATE papercraft::check papercraft::fab papercraft::model papercraft::sim
  benchmark::benchmark papercraft::warnings)
target_compile_definitions(bench_verify PRIVATE PAPERCRAFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_verify PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
