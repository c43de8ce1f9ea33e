# scan/ tests: reading scans, alignment and distances on synthetic scans (labelled synthetic), bad
# input; synthetic scans of the shell model's deformed scenes (the shelf; the stage set, 11 s).
papercraft_add_gtest(test_scan SOURCES test_scan.cpp
  LIBS papercraft::scan papercraft::fab papercraft::model)
papercraft_add_gtest(test_scan_shell SOURCES test_scan_shell.cpp
  LIBS papercraft::scan papercraft::check papercraft::fab papercraft::model papercraft::sim LABELS integration)
papercraft_add_gtest(test_scan_stage_set SOURCES test_scan_stage_set.cpp
  LIBS papercraft::scan papercraft::check papercraft::fab papercraft::model papercraft::sim LABELS integration)
