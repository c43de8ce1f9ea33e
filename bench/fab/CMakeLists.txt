# fab/ benchmarks (build/bin/bench_*): the visibility engine, support placement and sweeps, the
# unfolding, the whole fabrication, and the floor a first Cairo PDF puts under small unfoldings.
function(papercraft_fab_benchmark name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} papercraft::warnings)
  target_compile_definitions(${name} PRIVATE PAPERCRAFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PAPERCRAFT_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

# Cached buffers + per-candidate casts against re-rendering every view per candidate (Eq. 7).
papercraft_fab_benchmark(bench_visibility papercraft::fab benchmark::benchmark embree)
# Complete support placement and an 11-setting sweep on the jungle scene.
papercraft_fab_benchmark(bench_supports papercraft::fab papercraft::model
  papercraft::sim benchmark::benchmark)
# The jungle scene fabricated end to end (supports, unfolding, layout, guides, sheets, order).
papercraft_fab_benchmark(bench_fabricate papercraft::fab papercraft::model papercraft::sim
  benchmark::benchmark)
# A Debian mesh (CGAL's elephant, libcgal-demo) and the jungle scene unfolded.
papercraft_fab_benchmark(bench_unfold papercraft::fab papercraft::model benchmark::benchmark)
# What a first Cairo PDF costs in a fresh process, raw and through fab::write_sheets; it draws
# with Cairo directly, so it links Cairo as fab does.
papercraft_fab_benchmark(bench_pdf_floor papercraft::fab papercraft::common PkgConfig::CAIRO
  PkgConfig::CAIRO_FT)
