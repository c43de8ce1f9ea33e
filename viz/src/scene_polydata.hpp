#pragma once
// Internal: a scene as vtkPolyData (shared by the .vtp writers and the renderer).

#include <vtkPolyData.h>
#include <vtkSmartPointer.h>

#include <optional>

#include "papercraft/model/scene.hpp"
#include "papercraft/viz/render.hpp"

class vtkRenderer;

namespace papercraft::viz {

/// Live faces of every component, or of component `only` (index) if given.
vtkSmartPointer<vtkPolyData> faces_polydata(const model::Scene& scene,
                                            std::optional<std::size_t> only = std::nullopt);
/// Live edges of every component, or only those of kind `only_kind` if given.
vtkSmartPointer<vtkPolyData> edges_polydata(
    const model::Scene& scene, std::optional<model::EdgeKind> only_kind = std::nullopt);

/// Points `renderer`'s camera as `view` looks, renders it offscreen at width x height and returns
/// the picture (rows top to bottom). Shared by the scene and the field renders.
Image snapshot(vtkRenderer* renderer, const model::Camera& view, int width, int height);

}  // namespace papercraft::viz
