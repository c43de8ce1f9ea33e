# Extreme sizes (docs/reliability.md, "Extreme sizes"): a mesh of four million triangles, a scene
# of thousands of components, files beyond the bounds and the memory bound itself, run through the
# real `papercraft` binary with each run's peak memory measured.
papercraft_add_gtest(test_extreme_sizes SOURCES test_extreme_sizes.cpp LABELS slow)
add_dependencies(test_extreme_sizes papercraft)
