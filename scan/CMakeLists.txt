# scan/: scans of built and 3D-printed models measured against the designed scene or a mesh
# (PaperCraft3D §7.2): reading scans, alignment (principal axes or landmarks, then ICP with a
# robust loss), distances both ways, Hausdorff, per model. CGAL (AABB tree, kd tree,
# Polygon_mesh_processing) and Ceres (the pose) stay private.
papercraft_add_module(scan
  SOURCES
    src/scan_io.cpp
    src/closest.cpp
    src/align.cpp
    src/measure.cpp
    src/scan_report.cpp
  PUBLIC_DEPS papercraft::fab papercraft::model papercraft::common nlohmann_json::nlohmann_json
  PRIVATE_DEPS CGAL::CGAL Ceres::ceres Threads::Threads)
