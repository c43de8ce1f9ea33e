# accuracy/: accuracy reports of built scenes (PaperCraft3D §7.2, Table 3): vertex-pair
# measurement files, their errors against the virtual scene, and the errors predicted on a scene
# by the shell model's sag (check) and a Monte Carlo model of building by hand on the scene's
# pieces (fab's unfolding). Cairo stays inside this module's .cpp files (the figure).
papercraft_add_module(accuracy
  SOURCES
    src/measurements.cpp
    src/report.cpp
    src/report_text.cpp
    src/plot.cpp
    src/tolerance.cpp
    src/prediction.cpp
  PUBLIC_DEPS papercraft::check papercraft::fab papercraft::sim papercraft::model papercraft::common
  PRIVATE_DEPS PkgConfig::CAIRO)
