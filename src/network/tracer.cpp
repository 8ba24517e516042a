// The tracer's state and bookkeeping: the run in order (seeds, traces, closing rounds, seam
// clean-up), new pieces and their points, generators and their touching vectors.
#include "network/tracer.h"

namespace mhx::network::detail {

Tracer::Tracer(const medial::MedialObject& mo, const crossfield::CrossField& field, const Singularities& sing,
               const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact, const NetworkParams& params,
               const Closer& closer)
    : mo_(mo),
      field_(field),
      sing_(sing),
      model_(model),
      exact_(exact),
      params_(params),
      closer_(closer),
      grid_(std::max(mo.spacing, model.diagonal / 64)),
      line_grid_(std::max(mo.spacing, model.diagonal / 64)),
      meshes_(mo.surfaces.size()),
      gen_of_(generator_of_entity(mo)) {
  for (size_t l = 0; l < sing.lines.size(); ++l) {
    const auto& line = sing.lines[l];
    if (line.type == SingularityType::Type2 && line.surface.valid() && line.triangle >= 0)
      singular_triangle_[{line.surface.value, line.triangle}] = static_cast<int>(l);
    if (line.type == SingularityType::Type1 && line.surface.valid())
      for (size_t k = 0; k < line.polyline.size(); ++k)
        line_grid_.add(line.surface, line.polyline[k], static_cast<int>(l), 0, k);
  }
  // How far each Type-2 point is from the nearest other one on its surface.
  room_.assign(sing.lines.size(), std::numeric_limits<double>::infinity());
  for (const auto& [key, l] : singular_triangle_)
    for (const auto& [key2, l2] : singular_triangle_)
      if (l2 != l && key2.first == key.first)
        room_[l] = std::min(room_[l], (singular_point(l) - singular_point(l2)).norm());
}

LineNetwork Tracer::run() {
  net_.roots.assign(sing_.lines.size(), {});
  net_.seeded_ends.assign(sing_.lines.size(), 0);
  net_.line_partitions.assign(sing_.lines.size(), {});
  net_.sheet_partitions.assign(sing_.lines.size(), {});
  for (size_t l = 0; l < sing_.lines.size(); ++l) {
    const auto& line = sing_.lines[l];
    if (line.type == SingularityType::Type2)
      seed_type2(static_cast<int>(l));
    else if (!line.surface.valid() && line.edge.valid())
      seed_carried_type1(static_cast<int>(l));
    else if (line.surface.valid())
      project_entering_type1(static_cast<int>(l));
  }
  cap_ = 200 * static_cast<int>(std::max<size_t>(1, net_.streamlines.size())) + 1000;
  trace_queue(0);
  // Pieces whose partition surface would end at their medial line get their sheet's other
  // generator, and go on across the seams they reach into the sheets holding it.
  for (int round = 0; closer_ && round < params_.closing_rounds; ++round) {
    const size_t first = net_.streamlines.size();
    // Pieces along a seam last: one that took a generator carried on along the seam this
    // round (see finish_on_border) is closed by it already.
    const auto closings = closer_(net_);
    given_.clear();
    for (const bool along : {false, true})
      for (const auto& [piece_id, g_id] : closings) {
        const int piece = piece_id.value, g = g_id.value;
        if (net_.streamlines[piece].along_seam != along || (along && given_.count(piece))) continue;
        if (!add_generator(net_.streamlines[piece].associated, g)) continue;
        net_.closed.emplace_back(piece_id, g_id);
        if (net_.streamlines[piece].end == LineEnd::MedialEdge) carry_on(piece, g);
      }
    if (net_.streamlines.size() == first) break;
    trace_queue(first);
  }
  snap_to_seams();
  pin_seam_crossings();
  for (const auto& p : net_.streamlines) net_.dangling += p.end == LineEnd::Open;
  return std::move(net_);
}

const SurfaceMesh& Tracer::mesh(MedialSurfaceId s) {
  auto& m = meshes_[s.index()];
  if (!m) m = std::make_unique<SurfaceMesh>(build_surface_mesh(mo_, s));
  return *m;
}

std::optional<Vec3> Tracer::touch_to(int g, const Vec3& x) const {
  const auto foot = closest_on_generator(mo_.generators[g], model_, exact_, x);
  if (!foot) return std::nullopt;
  return *foot - x;
}

void Tracer::add_smooth_generators(MedialSurfaceId s, const Vec3& x, const Vec3& d, const Vec3& n,
                                   std::vector<GeneratorId>& have) {
  for (int g : generators(s)) {
    if (g < 0 || std::find(have.begin(), have.end(), GeneratorId(g)) != have.end()) continue;
    const auto t = touch_to(g, x);
    if (!t || t->norm() == 0) continue;
    const Vec3 c = t->cross(d);
    if (c.norm() > 1e-9 * t->norm() && std::abs(c.normalized().dot(n)) > std::cos(20 * kPi / 180)) have.emplace_back(g);
  }
  std::sort(have.begin(), have.end());
}

bool Tracer::bounds(int e, int f) const {
  const auto& ge = mo_.generators[e];
  const auto& gf = mo_.generators[f];
  if (ge.kind == EntityKind::Face || gf.kind != EntityKind::Face || ge.members.empty()) return false;
  const auto faces = faces_bounded_by(ge);
  for (int x : gf.members)
    if (std::count(faces.begin(), faces.end(), x)) return true;
  return false;
}

std::vector<int> Tracer::faces_bounded_by(const medial::Generator& gen) const {
  std::vector<int> faces;
  if (gen.kind == EntityKind::Edge) {
    for (FaceId f : model_.edges[gen.members.front()].faces)
      if (f.valid()) faces.push_back(f.value);
  } else if (gen.kind == EntityKind::Vertex) {
    for (FaceId f : model_.vertices[gen.members.front()].faces) faces.push_back(f.value);
  }
  return faces;
}

std::vector<int> Tracer::shared_generators(MedialSurfaceId s2, const std::vector<int>& assoc, const Vec3& x,
                                           const Vec3& x2, double r) const {
  std::vector<int> shared;
  auto is_face = [&](int g) { return mo_.generators[g].kind == EntityKind::Face; };
  for (int g2 : generators(s2)) {
    if (g2 < 0) continue;
    if (std::find(assoc.begin(), assoc.end(), g2) != assoc.end()) {
      shared.push_back(g2);
      continue;
    }
    for (int g : assoc)
      if ((bounds(g, g2) || bounds(g2, g) || (is_face(g) && is_face(g2))) &&
          (same_foot(g, g2, x, r) || same_foot(g, g2, x2, r))) {
        shared.push_back(g2);
        break;
      }
  }
  return shared;
}

int Tracer::new_piece(int singularity, int parent, MedialSurfaceId s) {
  Streamline p;
  p.singularity = SingularityId(singularity);
  p.parent = PieceId(parent);
  p.surface = s;
  const int id = static_cast<int>(net_.streamlines.size());
  p.root = parent < 0 ? PieceId(id) : net_.streamlines[parent].root;
  p.partition = parent < 0 ? PartitionId() : net_.streamlines[parent].partition;
  net_.streamlines.push_back(std::move(p));
  triangles_.emplace_back();
  return id;
}

void Tracer::push_point(int piece, const SurfacePoint& p) {
  auto& sl = net_.streamlines[piece];
  sl.polyline.push_back(p.x);
  sl.radius.push_back(radius_at(mesh(sl.surface), p));
  triangles_[piece].push_back(p.triangle);
  grid_.add(sl.surface, p.x, piece, sl.radius.back(), sl.polyline.size() - 1);
}

int Tracer::generation(int piece) const {
  int g = 0;
  for (int p = piece; net_.streamlines[p].parent.valid(); p = net_.streamlines[p].parent.value) ++g;
  return g;
}

void Tracer::push_point_raw(int piece, const Vec3& x, double r) {
  net_.streamlines[piece].polyline.push_back(x);
  net_.streamlines[piece].radius.push_back(r);
  triangles_[piece].push_back(-1);
}

}  // namespace mhx::network::detail
