#pragma once
// The library entry point of the physical check: supports placed on a loaded scene exactly as
// fabrication places them (fab::place_supports), then the shell model of the supported scene
// (simulate_scene) and the per-sample comparison with D(m) and Eq. 4 (compare_deformation);
// and the writer of its summary (simulate.json).

#include <nlohmann/json.hpp>
#include <vector>

#include "papercraft/check/simulate.hpp"
#include "papercraft/fab/fabricate.hpp"

namespace papercraft::check {

/// Everything the outputs of a simulation need.
struct Simulation {
  bool as_is = false;              ///< the scene's components taken as they are (no placement)
  fab::PlacedSupports placed;      ///< the supports and the supported scene (none when as_is)
  SimulationResult result;
  std::vector<DeformationRow> rows;
  double placement_seconds = 0.0;
};

/// Places supports with `placement` (unless `as_is`: then only the samples and l_m are made, with
/// no visibility weight), builds and solves the shell model with `options`, and compares it with
/// D(m) per sample. InputError named within the scene's file.
Simulation run_simulation(const fab::LoadedScene& loaded, fab::SupportOptions placement, bool as_is,
                          const SimulateOptions& options);

/// simulate.json without "seconds" and "files": the paper, the options, the placement, mesh and
/// solve figures, the extremes, every component and support, and the D(m) comparison per model.
fab::Json simulation_json(const fab::LoadedScene& loaded, const Simulation& simulation,
                          const SimulateOptions& options);

}  // namespace papercraft::check
