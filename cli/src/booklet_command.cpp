#include "booklet_command.hpp"

#include "command_entry.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "papercraft/common/errors.hpp"
#include "papercraft/common/files.hpp"
#include "papercraft/common/progress.hpp"
#include "papercraft/model/scene_io.hpp"
#include "papercraft/viz/render.hpp"

namespace papercraft::cli {
namespace {

// The orange the booklet shows new parts in.
const Eigen::Vector3d kNewColour(1.0, 0.55, 0.1);

// A world point through a perspective camera (VTK's: vertical view angle, the view's aspect) to
// pixel coordinates, rows from the top; false if it lies behind the camera.
bool project(const model::Camera& view, int width, int height, const Eigen::Vector3d& p, Eigen::Vector2d& px) {
  const Eigen::Vector3d f = (view.target - view.eye).normalized();
  const Eigen::Vector3d r = f.cross(view.up).normalized();
  const Eigen::Vector3d u = r.cross(f);
  const Eigen::Vector3d d = p - view.eye;
  const double z = d.dot(f);
  if (!(z > 1e-9)) return false;
  const double t = std::tan(0.5 * view.vertical_fov_deg * 3.14159265358979323846 / 180.0);
  const double ny = d.dot(u) / (z * t), nx = d.dot(r) / (z * t * static_cast<double>(width) / height);
  px = Eigen::Vector2d(0.5 * (nx + 1.0) * width, 0.5 * (1.0 - ny) * height);
  return true;
}

fab::BookletPicture picture_of(const viz::Image& image) {
  fab::BookletPicture p;
  p.width = image.width;
  p.height = image.height;
  p.rgb = image.rgb;
  return p;
}

// The scene with only `built`, the components in `added` painted orange.
model::Scene scene_so_far(const model::Scene& supported, const fab::BookletGroup& g) {
  model::Scene s = supported;
  const std::set<std::string> built(g.built.begin(), g.built.end());
  std::vector<model::SceneComponent>& comps = s.components();
  comps.erase(std::remove_if(comps.begin(), comps.end(), [&](const model::SceneComponent& c) {
                return !built.count(c.name) && std::find(g.added.begin(), g.added.end(), c.name) == g.added.end();
              }),
              comps.end());
  s.pins.clear();
  s.tapes.clear();
  model::Appearance fresh;
  fresh.name = "booklet_new_part";
  fresh.color = kNewColour;
  s.appearances.push_back(fresh);
  for (const std::string& name : g.added) {
    if (!s.has_component(name)) continue;
    s.component(name).color = kNewColour;
    s.paint(name, std::nullopt, fresh.name);
  }
  return s;
}

}  // namespace

fab::BookletPictures render_booklet_pictures(const model::Scene& supported, const fab::BookletPlan& plan, int width_px,
                                             int height_px) {
  viz::RenderOptions ro;
  ro.width_px = width_px;
  ro.height_px = height_px;
  model::Camera camera;  // a default view if the scene has none
  if (!supported.views.empty()) camera = supported.views.front();
  fab::BookletPictures out;
  Progress progress("rendering the booklet", plan.views.size() + plan.groups.size());
  std::size_t done = 0;
  for (const std::string& name : plan.views) {
    const auto it = std::find_if(supported.views.begin(), supported.views.end(),
                                 [&](const model::Camera& v) { return v.name == name; });
    if (it == supported.views.end()) throw InputError("booklet", "the scene has no key view '" + name + "'");
    out.cover.push_back(picture_of(viz::render(supported, *it, ro)));
    progress.update(++done);
  }
  for (const fab::BookletGroup& g : plan.groups) {
    fab::BookletPicture p = picture_of(viz::render(scene_so_far(supported, g), camera, ro));
    for (const fab::BookletGroup::Anchor& a : g.anchors) {
      Eigen::Vector2d px;
      if (project(camera, p.width, p.height, a.world, px) && px.x() >= 0 && px.y() >= 0 && px.x() <= p.width &&
          px.y() <= p.height) {
        p.numbers.emplace_back(a.number, px);
      }
    }
    out.groups.push_back(std::move(p));
    progress.update(++done);
  }
  progress.finish();
  return out;
}

int run_booklet(const BookletCommandOptions& o) {
  const std::filesystem::path plan_file = o.dir / "booklet.json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(plan_file, ec)) {
    throw InputError(plan_file.string(), "no such file: the folder is not one `papercraft fabricate` wrote (or from before "
                                         "the booklet; run fabricate again)");
  }
  const fab::BookletPlan plan = fab::booklet_plan_from_json(read_text_file(plan_file), plan_file.string());
  const model::Scene scene = model::load_scene(o.dir / plan.scene_file);
  viz::require_display();
  const fab::BookletPictures pictures = render_booklet_pictures(scene, plan, o.width_px, o.height_px);
  int pages = 0;
  const std::string pdf = fab::booklet_pdf(plan, pictures, &pages);
  write_file_atomically(o.dir / "booklet.pdf", pdf);
  std::printf("wrote %s: %d pages (cover, parts, %zu step groups)\n", (o.dir / "booklet.pdf").string().c_str(), pages,
              plan.groups.size());
  return 0;
}

}  // namespace papercraft::cli

PAPERCRAFT_COMMAND_ENTRY(booklet, papercraft::cli::BookletCommandOptions, papercraft::cli::run_booklet)
