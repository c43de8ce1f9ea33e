#pragma once
// `papercraft booklet DIR` (PaperCraft3D §6.4, drawn): the illustrated assembly booklet of a folder
// `fabricate` wrote, from its booklet.json and supported scene; and the pictures `fabricate`
// puts in the same booklet. Rendering is viz's (VTK, needs an X display); the PDF is fab's.

#include <filesystem>

#include "papercraft/fab/print/booklet.hpp"
#include "papercraft/model/scene.hpp"

namespace papercraft::cli {

struct BookletCommandOptions {
  std::filesystem::path dir;  // a folder `fabricate` wrote
  int width_px = 900, height_px = 600;
};

/// The booklet's pictures: the finished scene from each key view; after each group the scene so
/// far (the components the group built or attached in orange) from the first key view, with each
/// guide number the group matches at its place (projected through the view's camera; numbers
/// behind the camera or off the picture are left out).
fab::BookletPictures render_booklet_pictures(const model::Scene& supported, const fab::BookletPlan& plan, int width_px,
                                             int height_px);

/// Writes DIR/booklet.pdf from DIR/booklet.json and the supported scene it names. InputError if the
/// folder has no booklet.json (a fabrication from before the booklet: run fabricate again) or no
/// display is available.
int run_booklet(const BookletCommandOptions& options);

}  // namespace papercraft::cli
