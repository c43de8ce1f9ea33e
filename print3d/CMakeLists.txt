# print3d/: the comparison with 3D printing of PaperCraft3D §7.3: the printable solid of a scene
# (sheets thickened, components united with CGAL's corefinement), its printability, slicing with
# PrusaSlicer's command line, and the paper way's time fitted to Table 2 (Ceres). Above fab (the
# loaded scene) and sim (the sheets' offset solids); CGAL and Ceres stay private.
papercraft_add_module(print3d
  SOURCES
    src/solid.cpp
    src/solid_mesh.cpp
    src/mesh_files.cpp
    src/slicer.cpp
    src/paper_time.cpp
    src/print3d.cpp
    src/print3d_json.cpp
  PUBLIC_DEPS papercraft::fab papercraft::sim papercraft::model papercraft::common
    nlohmann_json::nlohmann_json
  PRIVATE_DEPS CGAL::CGAL Ceres::ceres)
# The project's slicer profile and Table 2 are read from the source tree's data/ unless
# PAPERCRAFT_DATA_DIR says otherwise.
set_source_files_properties(src/slicer.cpp src/paper_time.cpp PROPERTIES
  COMPILE_DEFINITIONS "PAPERCRAFT_PRINT3D_DATA_DIR=\"${PROJECT_SOURCE_DIR}/data\"")
