#include "sheet.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/partition_2.h>

#include <cmath>
#include <map>
#include <numbers>
#include <sstream>

#include "geometry.hpp"
#include "papercraft/common/errors.hpp"
#include "papercraft/common/format.hpp"

namespace papercraft::model::detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Traits = CGAL::Partition_traits_2<Kernel>;
using Point = Traits::Point_2;
using Polygon = Traits::Polygon_2;

void require_positive(double x, const char* what) {
  if (!std::isfinite(x)) throw InputError(std::string(what) + " is " + format_significant(x, 6) + "; it must be finite");
  if (!(x > 0.0)) {
    throw InputError(std::string(what) + " is " + format_significant(x, 6) +
                     " m; a sheet needs positive size (zero-area sheet)");
  }
}

std::vector<Eigen::Vector2d> regular_polygon(int sides, double radius) {
  std::vector<Eigen::Vector2d> p;
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * std::numbers::pi * k / sides;
    p.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return p;
}

double extent(const std::vector<Eigen::Vector2d>& p) {
  Eigen::Vector2d lo = p[0], hi = p[0];
  for (const auto& q : p) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return (hi - lo).maxCoeff();
}

}  // namespace

SheetOutline sheet_outline(const CreateSheet& op) {
  SheetOutline out;
  switch (op.shape) {
    case CreateSheet::Shape::Rectangle:
      require_positive(op.width_m, "sheet width");
      require_positive(op.height_m, "sheet height");
      out.points = {{0.0, 0.0}, {op.width_m, 0.0}, {op.width_m, op.height_m}, {0.0, op.height_m}};
      break;
    case CreateSheet::Shape::RegularPolygon:
      if (op.sides < 3) {
        throw InputError("a regular polygon sheet needs at least 3 sides, not " +
                         std::to_string(op.sides));
      }
      if (op.sides > 4096) throw InputError("a regular polygon sheet has at most 4096 sides");
      require_positive(op.radius_m, "sheet radius");
      out.points = regular_polygon(op.sides, op.radius_m);
      break;
    case CreateSheet::Shape::Circle:
      if (op.segments < 3) {
        throw InputError("a circle sheet needs at least 3 segments, not " +
                         std::to_string(op.segments));
      }
      if (op.segments > 4096) throw InputError("a circle sheet has at most 4096 segments");
      require_positive(op.radius_m, "sheet radius");
      out.points = regular_polygon(op.segments, op.radius_m);
      break;
    case CreateSheet::Shape::Outline: {
      if (op.outline.size() < 3) {
        throw InputError("a freeform outline needs at least 3 points, not " +
                         std::to_string(op.outline.size()));
      }
      for (std::size_t i = 0; i < op.outline.size(); ++i) {
        if (!op.outline[i].allFinite()) {
          throw InputError("outline point " + std::to_string(i) + " has a non-finite coordinate");
        }
      }
      out.points = op.outline;
      const double scale = extent(out.points);
      for (std::size_t i = 0; i < out.points.size(); ++i) {
        const auto& a = out.points[i];
        const auto& b = out.points[(i + 1) % out.points.size()];
        if ((a - b).norm() <= 1e-9 * scale) {
          throw InputError("outline points " + std::to_string(i) + " and " +
                           std::to_string((i + 1) % out.points.size()) + " coincide");
        }
      }
      break;
    }
  }
  const double area = geom::signed_area(out.points);
  out.length_scale = extent(out.points);
  if (!(std::abs(area) > 1e-12 * out.length_scale * out.length_scale)) {
    throw InputError("the sheet outline has zero area (zero-area sheet)");
  }
  if (area < 0.0) std::reverse(out.points.begin(), out.points.end());

  const double tol = 1e-9 * out.length_scale;
  if (geom::is_convex_ccw(out.points, tol)) {
    std::vector<std::size_t> all(out.points.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    out.faces.push_back(std::move(all));
    return out;
  }

  Polygon polygon;
  std::map<std::pair<double, double>, std::size_t> index_of;
  for (std::size_t i = 0; i < out.points.size(); ++i) {
    polygon.push_back(Point(out.points[i].x(), out.points[i].y()));
    if (!index_of.emplace(std::make_pair(out.points[i].x(), out.points[i].y()), i).second) {
      throw InputError("outline point " + std::to_string(i) + " repeats an earlier point");
    }
  }
  if (!polygon.is_simple()) {
    throw InputError("the freeform outline intersects itself; it must be a simple polygon");
  }
  std::vector<Polygon> parts;
  // Optimal partition (fewest convex faces, Greene's O(n^4) dynamic programme) for outlines a
  // person draws; Hertel-Mehlhorn (at most 4x optimal) beyond that size.
  if (out.points.size() <= 64) {
    CGAL::optimal_convex_partition_2(polygon.vertices_begin(), polygon.vertices_end(),
                                     std::back_inserter(parts), Traits());
  } else {
    CGAL::approx_convex_partition_2(polygon.vertices_begin(), polygon.vertices_end(),
                                    std::back_inserter(parts), Traits());
  }
  for (const Polygon& part : parts) {
    std::vector<std::size_t> face;
    for (auto it = part.vertices_begin(); it != part.vertices_end(); ++it) {
      auto found = index_of.find({it->x(), it->y()});
      PAPERCRAFT_ASSERT(found != index_of.end(), "convex partition made a new vertex");
      face.push_back(found->second);
    }
    std::vector<Eigen::Vector2d> pts;
    for (std::size_t i : face) pts.push_back(out.points[i]);
    if (geom::signed_area(pts) < 0.0) std::reverse(face.begin(), face.end());
    out.faces.push_back(std::move(face));
  }
  return out;
}

}  // namespace papercraft::model::detail
