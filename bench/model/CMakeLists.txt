# Kernel benchmarks (model/): crease, fold and undo on a 10,000-face component.
add_executable(bench_kernel
  bench_kernel.cpp)
target_link_libraries(bench_kernel PRIVATE papercraft::model papercraft::warnings benchmark::benchmark)
set_target_properties(bench_kernel PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
