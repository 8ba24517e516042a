// Lookups on the medial object for the network stage.
#include "network/lookup.h"

#include <algorithm>
#include <set>

namespace mhx::network {

std::map<std::pair<int, int>, int> generator_of_entity(const medial::MedialObject& mo) {
  std::map<std::pair<int, int>, int> out;
  for (size_t g = 0; g < mo.generators.size(); ++g)
    for (int m : mo.generators[g].members) out[{static_cast<int>(mo.generators[g].kind), m}] = static_cast<int>(g);
  return out;
}

std::optional<Eigen::Vector3d> foot_on_generator(const medial::Generator& g, const geometry::ExactGeometry& exact,
                                                 const Eigen::Vector3d& p) {
  if (g.kind != EntityKind::Face) return std::nullopt;
  std::optional<geometry::Foot> best;
  for (int f : g.members) {
    const auto foot = exact.project_to_face(FaceId(f), p);
    if (foot && (!best || foot->distance < best->distance)) best = foot;
  }
  if (!best) return std::nullopt;
  return best->point;
}

std::optional<Eigen::Vector3d> closest_on_generator(const medial::Generator& g, const geometry::BoundaryModel& model,
                                                    const geometry::ExactGeometry& exact, const Eigen::Vector3d& p) {
  std::optional<Eigen::Vector3d> best;
  double best_d = 1e300;
  auto offer = [&](const Eigen::Vector3d& q) {
    const double d = (q - p).norm();
    if (d < best_d) best_d = d, best = q;
  };
  std::set<int> edges, vertices;
  if (g.kind == EntityKind::Face) {
    for (int f : g.members) {
      if (const auto foot = exact.project_to_face(FaceId(f), p)) offer(foot->point);
      for (EdgeId e : model.faces[f].edges) edges.insert(e.value);
      for (VertexId v : model.faces[f].vertices) vertices.insert(v.value);
    }
  } else if (g.kind == EntityKind::Edge) {
    for (int e : g.members) {
      edges.insert(e);
      for (VertexId v : model.edges[e].vertices)
        if (v.valid()) vertices.insert(v.value);
    }
  } else {
    for (int v : g.members) vertices.insert(v);
  }
  // Edges and vertices matter where no face foot exists, or where they are closer: where the
  // nearest point of the face's surface lies just outside its trimmed domain (on its border),
  // the foot found may be another extremum, far across it (a sphere's other side).
  for (int e : edges)
    if (const auto foot = exact.project_to_edge(EdgeId(e), p)) offer(foot->point);
  for (int v : vertices) offer(model.vertices[v].point);
  return best;
}

std::optional<EdgeFoot> foot_on_medial_edge(const medial::MedialObject& mo, const medial::MedialEdge& e,
                                            const Eigen::Vector3d& p) {
  std::optional<EdgeFoot> best;
  double best_d = 1e300;
  const auto& pl = e.polyline;
  for (size_t i = 0; i + 1 < pl.size(); ++i) {
    const Eigen::Vector3d a = mo.points[pl[i]].position, ab = mo.points[pl[i + 1]].position - a;
    const bool flat = !(ab.squaredNorm() > 0);
    const double t = flat ? 0.0 : std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector3d q = a + t * ab;
    const double d = (q - p).norm();
    // A segment of zero length ties with its neighbour's end: it gives the point, not the direction.
    if (d < best_d) {
      best_d = d;
      best = EdgeFoot{q, flat ? Eigen::Vector3d::Zero() : Eigen::Vector3d(ab.normalized())};
    } else if (d == best_d && !flat && best->tangent.squaredNorm() == 0) {
      best->tangent = ab.normalized();
    }
  }
  return best;
}

std::optional<Eigen::Vector3d> closest_on_medial_edge(const medial::MedialObject& mo, const medial::MedialEdge& e,
                                                      const Eigen::Vector3d& p) {
  const auto f = foot_on_medial_edge(mo, e, p);
  if (!f) return std::nullopt;
  return f->point;
}

}  // namespace mhx::network
