#include "hexmesh/groups.h"

#include <algorithm>
#include <cctype>
#include <limits>
#include <map>
#include <unordered_map>

namespace mhx::hexmesh {

namespace {

/// The hex's six faces, each counter-clockwise seen from outside (as in quality.cpp).
constexpr int kFaces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};

struct QuadKeyHash {
  std::size_t operator()(const std::array<int, 4>& k) const {
    std::size_t h = 0;
    for (int v : k) h = h * 1000003u ^ static_cast<std::size_t>(v);
    return h;
  }
};

/// A name usable as a group name in every format: letters, digits, '_', '-' and '.' kept, the
/// rest replaced by '_'. Empty when nothing is left.
std::string clean_name(const std::string& name) {
  std::string out;
  for (const unsigned char c : name) out += std::isalnum(c) || c == '_' || c == '-' || c == '.' ? char(c) : '_';
  if (std::all_of(out.begin(), out.end(), [](char c) { return c == '_'; })) return {};
  return out;
}

/// The face nearest the quad's centre among those whose box holds it, if within the quad's size
/// (a quarter of its longest diagonal); else invalid.
FaceId quad_face(const std::array<int, 4>& q, const HexMesh& mesh, const geometry::BoundaryModel& model,
                 const geometry::ExactGeometry& exact) {
  Vec3 c = Vec3::Zero();
  for (int i : q) c += mesh.nodes[i] / 4;
  const double size =
      std::max((mesh.nodes[q[2]] - mesh.nodes[q[0]]).norm(), (mesh.nodes[q[3]] - mesh.nodes[q[1]]).norm());
  const double tol = 0.25 * size;
  FaceId best;
  double best_d = tol;
  for (size_t f = 0; f < model.faces.size(); ++f) {
    const auto& box = model.faces[f].bbox;
    if ((box.min() - c).maxCoeff() > best_d || (c - box.max()).maxCoeff() > best_d) continue;
    const FaceId id(static_cast<int>(f));
    if (const auto foot = exact.project_to_face(id, c); foot && foot->distance <= best_d) {
      best_d = foot->distance;
      best = id;
    }
  }
  return best;
}

/// Surface groups from the face of each quad: one per name, in the order of the faces' ids.
std::vector<SurfaceGroup> surface_groups(const std::vector<std::array<int, 4>>& quads,
                                         const std::vector<FaceId>& face_of, const geometry::BoundaryModel& model) {
  std::vector<SurfaceGroup> out;
  std::map<std::string, size_t> by_name;
  std::vector<int> group_of_face(model.faces.size(), -1);
  for (size_t f = 0; f < model.faces.size(); ++f) {
    std::string name = clean_name(model.faces[f].name);
    if (name.empty()) name = "face_" + std::to_string(f);
    const auto [it, fresh] = by_name.emplace(name, out.size());
    if (fresh) out.push_back({name, {}, {}});
    out[it->second].faces.push_back(FaceId(static_cast<int>(f)));
    group_of_face[f] = static_cast<int>(it->second);
  }
  for (size_t k = 0; k < quads.size(); ++k)
    if (face_of[k].valid()) out[group_of_face[face_of[k].index()]].quads.push_back(quads[k]);
  std::erase_if(out, [](const SurfaceGroup& g) { return g.quads.empty(); });
  return out;
}

/// The CAD edge a mesh edge (a, b) between outer quads on faces fa and fb lies along. Quads of
/// two faces meet only along an edge the faces share: the one such edge, or of several the
/// nearest to the mesh edge's middle. Quads of one face meet on a seam of it when both nodes
/// lie on the seam (within a tenth of the mesh edge's length), elsewhere inside the face.
EdgeId line_edge(int a, int b, FaceId fa, FaceId fb, const HexMesh& mesh, const geometry::BoundaryModel& model,
                 const geometry::ExactGeometry& exact) {
  const Vec3 &xa = mesh.nodes[a], &xb = mesh.nodes[b];
  const double tol = 0.1 * (xb - xa).norm();
  auto distance = [&](EdgeId e, const Vec3& x) {
    const double d = exact.distance_to_entity(EntityRef::edge(e), x);
    return d < 0 ? std::numeric_limits<double>::infinity() : d;
  };
  std::vector<EdgeId> candidates;
  for (const EdgeId e : model.face(fa).edges) {
    const auto& edge = model.edge(e);
    const bool joins = edge.faces[0] == fa ? edge.faces[1] == fb : edge.faces[0] == fb && edge.faces[1] == fa;
    if (edge.degenerate || !joins || (fa == fb && !edge.seam)) continue;
    if (fa == fb && (distance(e, xa) > tol || distance(e, xb) > tol)) continue;
    candidates.push_back(e);
  }
  if (candidates.size() <= 1) return candidates.empty() ? EdgeId() : candidates[0];
  const Vec3 mid = 0.5 * (xa + xb);
  return *std::min_element(candidates.begin(), candidates.end(),
                           [&](EdgeId e1, EdgeId e2) { return distance(e1, mid) < distance(e2, mid); });
}

/// Curve groups: the mesh edges of outer quads whose two quads lie on the two faces of a CAD
/// edge (or on one face across its seam), by edge.
std::vector<CurveGroup> curve_groups(const std::vector<std::array<int, 4>>& quads, const std::vector<FaceId>& face_of,
                                     const HexMesh& mesh, const geometry::BoundaryModel& model,
                                     const geometry::ExactGeometry& exact) {
  std::map<std::array<int, 2>, std::vector<FaceId>> sides;  // mesh edge (low, high) -> faces of its quads
  for (size_t k = 0; k < quads.size(); ++k)
    for (int i = 0; i < 4; ++i) {
      const int a = quads[k][i], b = quads[k][(i + 1) % 4];
      sides[{std::min(a, b), std::max(a, b)}].push_back(face_of[k]);
    }
  std::vector<char> has_seam(model.faces.size(), 0);
  for (const auto& e : model.edges)
    if (e.seam && e.faces[0].valid()) has_seam[e.faces[0].index()] = 1;
  std::map<int, std::vector<std::array<int, 2>>> by_edge;
  for (const auto& [line, faces] : sides) {
    if (faces.size() != 2 || !faces[0].valid() || !faces[1].valid()) continue;
    if (faces[0] == faces[1] && !has_seam[faces[0].index()]) continue;  // inside a face: no CAD edge
    if (const EdgeId e = line_edge(line[0], line[1], faces[0], faces[1], mesh, model, exact); e.valid())
      by_edge[e.value].push_back(line);
  }
  std::vector<CurveGroup> out;
  for (auto& [e, lines] : by_edge) out.push_back({"edge_" + std::to_string(e), EdgeId(e), std::move(lines)});
  return out;
}

}  // namespace

std::vector<std::array<int, 4>> outer_quads(const HexMesh& mesh) {
  std::unordered_map<std::array<int, 4>, std::pair<int, std::array<int, 4>>, QuadKeyHash> uses;
  std::vector<std::array<int, 4>> order;  // sorted keys in first-use order
  uses.reserve(3 * mesh.hexes.size());
  for (const auto& h : mesh.hexes)
    for (const auto& f : kFaces) {
      const std::array<int, 4> cyclic = {h[f[0]], h[f[1]], h[f[2]], h[f[3]]};
      std::array<int, 4> key = cyclic;
      std::sort(key.begin(), key.end());
      auto [it, fresh] = uses.try_emplace(key, 0, cyclic);
      ++it->second.first;
      if (fresh) order.push_back(key);
    }
  std::vector<std::array<int, 4>> out;
  for (const auto& key : order)
    if (const auto& u = uses.at(key); u.first == 1) out.push_back(u.second);
  return out;
}

MeshGroups mesh_groups(const HexMesh& mesh, const geometry::BoundaryModel& model,
                       const geometry::ExactGeometry& exact) {
  MeshGroups out;
  for (const BlockId b : mesh.block) out.blocks = std::max(out.blocks, b.value + 1);
  const auto quads = outer_quads(mesh);
  std::vector<FaceId> face_of(quads.size());
  for (size_t k = 0; k < quads.size(); ++k) {
    face_of[k] = quad_face(quads[k], mesh, model, exact);
    out.unassigned_quads += !face_of[k].valid();
  }
  out.surfaces = surface_groups(quads, face_of, model);
  out.curves = curve_groups(quads, face_of, mesh, model, exact);
  std::vector<char> followed(model.edges.size(), 0);
  for (const auto& c : out.curves) followed[c.edge.index()] = 1;
  for (size_t e = 0; e < model.edges.size(); ++e)
    if (!followed[e] && !model.edges[e].seam && !model.edges[e].degenerate)
      out.edges_not_followed.push_back(EdgeId(static_cast<int>(e)));
  return out;
}

}  // namespace mhx::hexmesh
