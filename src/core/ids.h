// Typed integer ids, so that a face id can never be passed where an edge id is expected.
#pragma once
#include <compare>
#include <cstdint>
#include <functional>
#include <ostream>
#include <vector>

namespace mhx {

/// \brief A 0-based index tagged with the kind of thing it indexes; -1 is "none".
template <class Tag>
struct Id {
  std::int32_t value = -1;
  constexpr Id() = default;
  constexpr explicit Id(std::int32_t v) : value(v) {}
  constexpr bool valid() const { return value >= 0; }
  constexpr std::size_t index() const { return static_cast<std::size_t>(value); }
  constexpr auto operator<=>(const Id&) const = default;
};

using FaceId = Id<struct FaceTag>;              ///< a face of the boundary model
using EdgeId = Id<struct EdgeTag>;              ///< an edge of the boundary model
using VertexId = Id<struct VertexTag>;          ///< a vertex of the boundary model
using MedialSurfaceId = Id<struct MSurfTag>;    ///< a medial surface (sheet)
using MedialEdgeId = Id<struct MEdgeTag>;       ///< a medial edge (seam)
using MedialVertexId = Id<struct MVertTag>;     ///< a medial vertex (junction)
using BlockId = Id<struct BlockTag>;            ///< a region of the block decomposition
using GeneratorId = Id<struct GenTag>;          ///< a generator of the medial object (medial::MedialObject::generators)
using SingularityId = Id<struct SingTag>;       ///< a singularity line (network::Singularities::lines)
using PieceId = Id<struct PieceTag>;            ///< a streamline piece (network::LineNetwork::streamlines)
using PartitionId = Id<struct PartitionTag>;    ///< a partition surface

/// \brief The plain indices of a list of ids, and the ids of a list of indices (for code that
/// works on index sets, at the boundary of a typed data model).
template <class Tag>
std::vector<std::int32_t> values(const std::vector<Id<Tag>>& ids) {
  std::vector<std::int32_t> out;
  out.reserve(ids.size());
  for (const Id<Tag> id : ids) out.push_back(id.value);
  return out;
}
template <class IdType>
std::vector<IdType> ids_of(const std::vector<std::int32_t>& values) {
  std::vector<IdType> out;
  out.reserve(values.size());
  for (const std::int32_t v : values) out.emplace_back(v);
  return out;
}

/// \brief An id prints as its index (-1 for none).
template <class Tag>
std::ostream& operator<<(std::ostream& os, Id<Tag> id) {
  return os << id.value;
}

/// \brief Kind of boundary entity a touching vector can end on.
enum class EntityKind : std::uint8_t { Face = 0, Edge = 1, Vertex = 2 };

/// \brief A reference to one boundary entity (face, edge or vertex) by kind and index.
struct EntityRef {
  EntityKind kind = EntityKind::Face;
  std::int32_t index = -1;
  constexpr auto operator<=>(const EntityRef&) const = default;
  static constexpr EntityRef face(FaceId f) { return {EntityKind::Face, f.value}; }
  static constexpr EntityRef edge(EdgeId e) { return {EntityKind::Edge, e.value}; }
  static constexpr EntityRef vertex(VertexId v) { return {EntityKind::Vertex, v.value}; }
};

}  // namespace mhx

template <class Tag>
struct std::hash<mhx::Id<Tag>> {
  std::size_t operator()(const mhx::Id<Tag>& id) const noexcept { return std::hash<std::int32_t>{}(id.value); }
};
