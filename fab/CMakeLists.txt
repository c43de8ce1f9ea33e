# fab/: fabrication: stability, deformation, visibility and the support search of §5-6.1
# (issue 5); guides, unfolding, sheets and the assembly order (issue 6). Uses model and sim.
set(PAPERCRAFT_FAB_SOURCES src/fab_scene.cpp src/candidates.cpp src/supports.cpp src/support_components.cpp)
list(APPEND PAPERCRAFT_FAB_SOURCES src/simulate.cpp)  # the shell model of a fabricated scene (issue 7)
set(PAPERCRAFT_FAB_PRIVATE_DEPS CGAL::CGAL)
# --- unfolding and layout (issue 6, §6.3) ---
list(APPEND PAPERCRAFT_FAB_SOURCES src/unfold.cpp src/layout.cpp)
list(APPEND PAPERCRAFT_FAB_PRIVATE_DEPS nlohmann_json::nlohmann_json)
# --- end unfolding and layout ---
# The Embree visibility engine (fab/src/visibility.cpp) adds itself here.
include(${CMAKE_CURRENT_SOURCE_DIR}/visibility.cmake OPTIONAL)
# The sheet renderer (fab/src/sheet_output.cpp) adds itself here.
include(${CMAKE_CURRENT_SOURCE_DIR}/sheets.cmake OPTIONAL)
# Assembly guides and the assembly order (fab/src/guides.cpp, assembly_order.cpp) add themselves here.
include(${CMAKE_CURRENT_SOURCE_DIR}/guides.cmake OPTIONAL)
papercraft_add_module(fab
  SOURCES ${PAPERCRAFT_FAB_SOURCES}
  PUBLIC_DEPS papercraft::model papercraft::sim papercraft::common
  PRIVATE_DEPS ${PAPERCRAFT_FAB_PRIVATE_DEPS})
