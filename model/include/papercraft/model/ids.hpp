#pragma once
// Typed index handles with stable ids (docs/architecture.md, "Data model"). An id names one
// element for the life of a component: ids are allocated in increasing order and never reused,
// not even after undo, so a history record, a guide or an assembly step can keep naming an
// element.

#include <compare>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>

namespace papercraft::model {

template <class Tag>
struct Id {
  static constexpr std::uint32_t invalid_value = std::numeric_limits<std::uint32_t>::max();

  std::uint32_t value = invalid_value;

  constexpr Id() = default;
  constexpr explicit Id(std::uint32_t v) : value(v) {}
  constexpr bool valid() const { return value != invalid_value; }
  constexpr std::size_t index() const { return value; }
  constexpr auto operator<=>(const Id&) const = default;
};

struct VertexTag {
  static constexpr char prefix = 'v';
};
struct EdgeTag {
  static constexpr char prefix = 'e';
};
struct FaceTag {
  static constexpr char prefix = 'f';
};

using VertexId = Id<VertexTag>;
using EdgeId = Id<EdgeTag>;
using FaceId = Id<FaceTag>;

/// "v12", "e3", "f0", or "v-" for an invalid id: the names used in messages.
template <class Tag>
std::string to_string(Id<Tag> id) {
  if (!id.valid()) return std::string(1, Tag::prefix) + "-";
  return std::string(1, Tag::prefix) + std::to_string(id.value);
}

}  // namespace papercraft::model

template <class Tag>
struct std::hash<papercraft::model::Id<Tag>> {
  std::size_t operator()(papercraft::model::Id<Tag> id) const noexcept {
    return std::hash<std::uint32_t>{}(id.value);
  }
};
