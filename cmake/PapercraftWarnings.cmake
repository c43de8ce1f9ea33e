# Shared compile options for in-tree targets: link papercraft::warnings privately.
add_library(papercraft_warnings INTERFACE)
add_library(papercraft::warnings ALIAS papercraft_warnings)
target_compile_options(papercraft_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  -Woverloaded-virtual -Wimplicit-fallthrough
  # GCC 12 false positives: -Wrestrict inside std::string concatenation (GCC bug 105329) and
  # -Wmaybe-uninitialized on std::optional / std::variant members at -O2 and above (bug 80635).
  # -Wnull-dereference is left out: at -O3 it fires inside CGAL's and VTK's templates.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict -Wno-maybe-uninitialized>)
if(PAPERCRAFT_WERROR)
  target_compile_options(papercraft_warnings INTERFACE -Werror)
endif()

# papercraft_add_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One library target per module, with the alias papercraft::NAME used in-tree (docs/architecture.md, "Modules").
function(papercraft_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(papercraft_${name} ${ARG_SOURCES})
  add_library(papercraft::${name} ALIAS papercraft_${name})
  target_include_directories(papercraft_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(papercraft_${name} PUBLIC ${ARG_PUBLIC_DEPS}
    PRIVATE papercraft::warnings ${ARG_PRIVATE_DEPS})
  set_target_properties(papercraft_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
