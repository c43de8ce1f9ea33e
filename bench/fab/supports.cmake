# Benchmark of complete support placement and of an 11-setting sweep on the jungle scene (issue 5's
# budgets: < 2 s, and < 2x one run). Run build/bin/bench_supports.
add_executable(bench_supports bench_supports.cpp)
target_link_libraries(bench_supports PRIVATE papercraft::fab papercraft::model papercraft::sim papercraft::warnings
  benchmark::benchmark)
target_compile_definitions(bench_supports PRIVATE PAPERCRAFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_supports PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
