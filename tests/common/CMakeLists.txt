papercraft_add_gtest(test_common SOURCES test_files.cpp test_limits.cpp LIBS papercraft::common)
