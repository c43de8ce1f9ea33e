# Configures the project with one dependency hidden and checks that configure fails with a
# message naming the Debian package to install (a fresh machine's first failure should say
# what to install).
# Usage: cmake -DSOURCE_DIR=... -DWORK_DIR=... -DPACKAGE=CGAL -DDEBIAN=libcgal-dev -P this.cmake
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(
  COMMAND "${CMAKE_COMMAND}" -S "${SOURCE_DIR}" -B "${WORK_DIR}" -G Ninja
          -DCMAKE_DISABLE_FIND_PACKAGE_${PACKAGE}=TRUE
          -DPAPERCRAFT_BUILD_TESTS=OFF -DPAPERCRAFT_BUILD_BENCHMARKS=OFF
  RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(REMOVE_RECURSE "${WORK_DIR}")
if(result EQUAL 0)
  message(FATAL_ERROR "configure succeeded although ${PACKAGE} was hidden")
endif()
# CMake wraps long messages: compare with the whitespace folded.
string(REGEX REPLACE "[ \t\r\n]+" " " text "${err}${out}")
string(FIND "${text}" "Install the Debian package '${DEBIAN}'" found)
if(found EQUAL -1)
  message(FATAL_ERROR "configure failed without naming '${DEBIAN}':\n${err}")
endif()
message(STATUS "hiding ${PACKAGE}: configure fails and names ${DEBIAN}")
