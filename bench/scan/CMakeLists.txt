# scan/ benchmarks (build/bin/bench_*): a scan aligned to the stage set and measured.
add_executable(bench_scan bench_scan.cpp)
target_link_libraries(bench_scan PRIVATE papercraft::scan papercraft::fab papercraft::model
  benchmark::benchmark papercraft::warnings)
target_compile_definitions(bench_scan PRIVATE PAPERCRAFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_scan PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
