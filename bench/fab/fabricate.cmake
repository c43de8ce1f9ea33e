# Issue 6's end-to-end budget: the jungle scene fabricated (supports, unfolding, layout, guides,
# sheets written as PNG/PDF/SVG, assembly order) in under 5 s. Run build/bin/bench_fabricate.
add_executable(bench_fabricate bench_fabricate.cpp)
target_link_libraries(bench_fabricate PRIVATE papercraft::fab papercraft::model papercraft::sim papercraft::warnings
  benchmark::benchmark)
target_compile_definitions(bench_fabricate PRIVATE PAPERCRAFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(bench_fabricate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
