# check/: the physical check of a fabricated scene, above fab and sim: the shell model of the scene
# with its supports (sim/fem), solved under self-weight, the supports' buckling, and the per-sample
# comparison with the paper's D(m) and Eq. 4.
papercraft_add_module(check
  SOURCES
    src/simulate.cpp
    src/simulation.cpp
    src/verify.cpp
    src/physics.cpp
  PUBLIC_DEPS papercraft::fab papercraft::sim papercraft::model papercraft::common)
