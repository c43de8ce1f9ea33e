# check/ tests: the shell model of fabricated scenes and its comparison with D(m) and Eq. 4, on
# fixtures (fast) and on the example scenes (slow).
papercraft_add_gtest(test_simulate SOURCES test_simulate.cpp
  LIBS papercraft::check papercraft::fab papercraft::model papercraft::sim)
papercraft_add_gtest(test_simulate_scenes SOURCES test_simulate_scenes.cpp
  LIBS papercraft::check papercraft::fab papercraft::model papercraft::sim LABELS slow)
# Verification as built (check/verify.hpp): fixtures.
papercraft_add_gtest(test_verify SOURCES test_verify.cpp
  LIBS papercraft::check papercraft::fab papercraft::model papercraft::sim)
papercraft_add_gtest(test_verify_scenes SOURCES test_verify_scenes.cpp
  LIBS papercraft::check papercraft::fab papercraft::model papercraft::sim LABELS slow)
# Placement that passes verification (check/physics.hpp): fixtures.
papercraft_add_gtest(test_physics SOURCES test_physics.cpp
  LIBS papercraft::check papercraft::fab papercraft::model papercraft::sim nlohmann_json::nlohmann_json)
