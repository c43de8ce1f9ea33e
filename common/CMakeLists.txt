# common/: what every module needs and nothing else: the three error tiers, staged atomic
# outputs, progress on a terminal and number text.
papercraft_add_module(common
  SOURCES
    src/files.cpp
    src/format.cpp
    src/progress.cpp)
