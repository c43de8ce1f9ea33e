# Faults while writing outputs: read-only directory, full disk, file-size limit, SIGKILL during a
# run (docs/reliability-faults.md). The tests run the real `papercraft` binary; no X display.
papercraft_add_gtest(test_faults SOURCES test_faults.cpp LABELS integration)
add_dependencies(test_faults papercraft)
