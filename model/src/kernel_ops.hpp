#pragma once
// Internal: the kernel's building blocks inside a transaction, so composite tools (§4.1 folds,
// bends, symmetric folds, multi-face extensions) are one history record and one undo step.

#include <optional>
#include <string>
#include <vector>

#include "papercraft/model/component.hpp"
#include "papercraft/model/operation.hpp"
#include "transaction.hpp"

namespace papercraft::model {

/// SPLIT along the material line through m0 and m1 (see operations.cpp). With `allow_existing`,
/// a line that runs along existing edges splits nothing and returns no edges instead of throwing.
std::vector<EdgeId> crease_in(Transaction& tx, FaceId seed, const Eigen::Vector2d& m0,
                              const Eigen::Vector2d& m1, Crease::Scope scope,
                              bool allow_existing = false);
/// ROTATE: sets edge e's signed fold angle (radians, + valley); returns the hinge edges.
std::vector<EdgeId> fold_in(Transaction& tx, EdgeId e, double target_rad, std::optional<FaceId> moving);
/// EXTEND: a coplanar face on boundary edge e reaching material points q0, q1.
FaceId extend_in(Transaction& tx, EdgeId e, const Eigen::Vector2d& q0, const Eigen::Vector2d& q1);

namespace detail {
enum class EdgePreference { Any, Interior, Boundary };
EdgeId resolve_edge(const Component& c, const EdgeSelector& s, EdgePreference preference);
void require_sheet(const Component& c);
void require_geometry(const Component& c);
void require_finite(double x, const std::string& what);
void require_finite(const Eigen::Vector3d& p, const std::string& what);
void require_finite(const PointSpec& p, const std::string& what);
void require_finite(const FaceSelector& s, const std::string& what);
void require_finite(const EdgeSelector& s, const std::string& what);
/// First live descendant of an edge (invalid if it was removed).
EdgeId live_descendant(const Component& c, EdgeId e);
}  // namespace detail

}  // namespace papercraft::model
