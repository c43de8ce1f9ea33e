#pragma once
// Chosen supports become components (PaperCraft3D §7: "Since support structures and assembly
// guides can be treated as components themselves, they are stored in exactly the same way as any
// of the user's models. These structures are either pinned or taped to the faces to which they
// are attached."): a prism is a sheet creased into three panels folded into a triangular tube,
// its seam (the last panel's free edge on the first's) taped, with a glue tab at each end, placed
// along the support's axis and pinned to the model's face and to the ground; a tab support extends
// the model's own face to the ground.

#include <string>
#include <vector>

#include "papercraft/fab/support/supports.hpp"
#include "papercraft/model/scene.hpp"

namespace papercraft::fab {

struct AddedSupport {
  int candidate = 0;
  std::string component;   ///< the new component's name ("" for a tab, which extends the model)
  std::string attached_to; ///< the model component it is glued to
  std::string stands_on;   ///< the ground component under its foot, "" for the bare ground
};

/// Adds every chosen support of `result` to `scene` (the scene the FabScene was built from), in
/// model units; returns what was added. The tabs lie `paper_thickness_m` (physical) off the faces
/// they are glued to, as the pins' gap says; each glued tab is on the panel whose tab covers most
/// of the face it is glued to, and its pin names the face (in that face's plane) it covers most.
/// Each prism adds two pins (one if it stands on the bare ground) and one tape, its seam (both
/// edges in its own component). Support components are white (§5.4: "white pixels are supports").
std::vector<AddedSupport> add_supports_to_scene(model::Scene& scene, const FabScene& fab, const SupportResult& result,
                                                double paper_thickness_m = 1e-4);

}  // namespace papercraft::fab
