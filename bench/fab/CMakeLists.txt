# fab/ benchmarks.
include(${CMAKE_CURRENT_SOURCE_DIR}/visibility.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/supports.cmake OPTIONAL)
