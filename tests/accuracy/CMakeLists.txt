# accuracy/ tests: the measurement files, the statistics on the paper's Table 3, the figure, the
# hand-build Monte Carlo model and the shell model's sag term on fixtures.
papercraft_add_gtest(test_accuracy SOURCES test_measurements.cpp test_report.cpp
  LIBS papercraft::accuracy nlohmann_json::nlohmann_json)
papercraft_add_gtest(test_accuracy_prediction SOURCES test_prediction.cpp
  LIBS papercraft::accuracy papercraft::check papercraft::fab papercraft::model papercraft::sim)
