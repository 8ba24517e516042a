// Small lookups on the medial object shared by the network stage: which generator a boundary
// entity belongs to, the foot of a point on a generator, the nearest point of a medial edge.
#pragma once
#include <Eigen/Core>
#include <map>
#include <optional>
#include <utility>

#include "geometry/geometry.h"
#include "medial/medial_object.h"

namespace mhx::network {

/// \brief Generator index of every boundary entity that is a generator or a member of one,
/// keyed by (EntityKind, index).
std::map<std::pair<int, int>, int> generator_of_entity(const medial::MedialObject& mo);

/// \brief Nearest foot of p inside the faces of generator g (nullopt if none projects inside).
std::optional<Eigen::Vector3d> foot_on_generator(const medial::Generator& g, const geometry::ExactGeometry& exact,
                                                 const Eigen::Vector3d& p);

/// \brief The closest point of p on generator g, with the faces' edges and vertices as fallback
/// where no foot lies inside a face (near its border), so that it is always on the boundary.
std::optional<Eigen::Vector3d> closest_on_generator(const medial::Generator& g, const geometry::BoundaryModel& model,
                                                    const geometry::ExactGeometry& exact, const Eigen::Vector3d& p);

/// \brief The point of medial edge `e`'s polyline nearest to p, and the unit direction of the
/// segment it lies on (zero where only segments of zero length are that near).
struct EdgeFoot {
  Eigen::Vector3d point, tangent;
};
std::optional<EdgeFoot> foot_on_medial_edge(const medial::MedialObject& mo, const medial::MedialEdge& e,
                                            const Eigen::Vector3d& p);

/// \brief The point of medial edge `e`'s polyline nearest to p (nullopt if it has no segment).
std::optional<Eigen::Vector3d> closest_on_medial_edge(const medial::MedialObject& mo, const medial::MedialEdge& e,
                                                      const Eigen::Vector3d& p);

}  // namespace mhx::network
