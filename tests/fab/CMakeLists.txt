# fab/ tests.
include(${CMAKE_CURRENT_SOURCE_DIR}/visibility.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/sheets.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/guides.cmake OPTIONAL)
# Support placement (§5-6.1) on hand-computed scenes (tests/fab/scenes).
papercraft_add_gtest(test_supports SOURCES test_supports.cpp LIBS papercraft::fab papercraft::model papercraft::sim)
# The paper's qualitative results (Fig. 10, §5.4 many views) on the example scenes.
papercraft_add_gtest(test_support_studies SOURCES test_support_studies.cpp LIBS papercraft::fab papercraft::model papercraft::sim
  LABELS integration)
# The shell model of fabricated scenes and its comparison with D(m) and Eq. 4 (issue 7).
papercraft_add_gtest(test_simulate SOURCES test_simulate.cpp LIBS papercraft::fab papercraft::model papercraft::sim)
papercraft_add_gtest(test_simulate_scenes SOURCES test_simulate_scenes.cpp LIBS papercraft::fab papercraft::model papercraft::sim
  LABELS slow)
# --- unfolding and layout tests (issue 6, §6.3) ---
# Fixtures, the example scenes and CGAL's sample meshes (libcgal-demo, unpacked at test time);
# test_layout also runs `papercraft unfold`.
papercraft_add_gtest(test_unfold SOURCES test_unfold.cpp LIBS papercraft::fab papercraft::model)
papercraft_add_gtest(test_layout SOURCES test_layout.cpp LIBS papercraft::fab papercraft::model nlohmann_json::nlohmann_json)
if(TARGET papercraft)
  add_dependencies(test_layout papercraft)
endif()
# --- end unfolding and layout tests ---
