# fab/ benchmarks.
include(${CMAKE_CURRENT_SOURCE_DIR}/visibility.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/supports.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/fabricate.cmake OPTIONAL)
# --- unfolding and layout benchmark (issue 6, §6.3) ---
# build/bin/bench_unfold: a Debian mesh (CGAL's elephant, libcgal-demo) and the jungle scene.
add_executable(bench_unfold bench_unfold.cpp)
target_link_libraries(bench_unfold PRIVATE papercraft::fab papercraft::model papercraft::warnings benchmark::benchmark)
target_compile_definitions(bench_unfold PRIVATE PAPERCRAFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PAPERCRAFT_BINARY_DIR="${PROJECT_BINARY_DIR}")
set_target_properties(bench_unfold PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# --- end unfolding and layout benchmark ---
# --- the PDF floor (issue 6's Blender comparison on small meshes) ---
# build/bin/bench_pdf_floor: what a first Cairo PDF costs in a fresh process, raw and through
# fab::write_sheets; it draws with Cairo directly, so it links Cairo as fab does.
add_executable(bench_pdf_floor bench_pdf_floor.cpp)
target_link_libraries(bench_pdf_floor PRIVATE papercraft::fab papercraft::common papercraft::warnings
  PkgConfig::CAIRO PkgConfig::CAIRO_FT)
set_target_properties(bench_pdf_floor PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# --- end PDF floor ---
