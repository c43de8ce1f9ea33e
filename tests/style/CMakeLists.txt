# The naming style of docs/codingstyle.md, checked by clang-tidy (.clang-tidy) on every source of
# the libraries and the program (scripts/check-naming). It parses the whole tree once (about
# 10 minutes of CPU here), so it is labelled slow and given its own time limit.
add_test(NAME style.naming
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-naming --build-dir ${PROJECT_BINARY_DIR})
set_tests_properties(style.naming PROPERTIES LABELS slow TIMEOUT 2400)

# No function over 150 lines in the libraries and the program (docs/codingstyle.md), by ctags.
add_test(NAME style.function_length COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-function-length 150)
set_tests_properties(style.function_length PROPERTIES LABELS unit)
