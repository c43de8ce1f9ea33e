#pragma once
// What the support, print and check bindings share: a placement kept with the scene and the
// problem it was placed on, and the keyword overrides of every call that places supports.

#include <memory>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "papercraft/fab/fabricate.hpp"

namespace papercraft::python {

/// Supports placed on a loaded scene, with the problem (samples, l_m) they were placed on.
struct Placement {
  std::shared_ptr<fab::LoadedScene> loaded;
  std::unique_ptr<fab::SupportProblem> problem;
  fab::PlacedSupports placed;
};

/// SupportOverrides from keyword arguments (TypeError for an unknown one).
fab::SupportOverrides overrides_from(const py::kwargs& kwargs, const std::string& what);
/// `options` as given (validated), else the scene's resolved with the keyword overrides.
fab::SupportOptions resolve_options(const fab::LoadedScene& loaded, const std::optional<fab::SupportOptions>& options,
                                    const py::kwargs& kwargs, const std::string& what);

}  // namespace papercraft::python
