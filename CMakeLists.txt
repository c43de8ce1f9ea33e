cmake_minimum_required(VERSION 3.22)
project(PaperCraft3D VERSION 0.1.0 LANGUAGES C CXX)

# PaperCraft3D research testbed: paper-based 3D modeling and scene fabrication
# (Paczkowski, Dorsey, Rushmeier, Kim, IEEE TVCG). See README.md and docs/.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PAPERCRAFT_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(PAPERCRAFT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PAPERCRAFT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PAPERCRAFT_BUILD_PYTHON "Build the papercraft Python module (pybind11; docs/python.md)" ON)
option(PAPERCRAFT_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; scripts/fuzz)" OFF)
option(PAPERCRAFT_CLI_PLUGINS "Load the command families as shared modules on demand (cli/CMakeLists.txt); off links one program" ON)
include(GNUInstallDirs)

find_program(PAPERCRAFT_CCACHE ccache)
if(PAPERCRAFT_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${PAPERCRAFT_CCACHE}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(PapercraftDependencies)
include(PapercraftWarnings)

# Modules, in dependency order (docs/architecture.md, "Modules"): common <- model, sim <- fab <-
# check, experiments <- cli; viz uses model only.
add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(sim)
add_subdirectory(fab)
add_subdirectory(check)
add_subdirectory(print3d)
add_subdirectory(accuracy)
add_subdirectory(scan)
add_subdirectory(viz)
add_subdirectory(experiments)
add_subdirectory(cli)
if(PAPERCRAFT_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(PAPERCRAFT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PAPERCRAFT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(PAPERCRAFT_FUZZ)
  include(PapercraftFuzz)
  add_subdirectory(tests/fuzz)
endif()
