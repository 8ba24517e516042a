// Exact closest-point queries on the CAD geometry (OpenCASCADE projectors and classifiers),
// used to refine medial points and to validate radii.
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepClass3d_SolidClassifier.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRepGProp_Face.hxx>
#include <BRepTools.hxx>
#include <BRepTopAdaptor_FClass2d.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <ElSLib.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <GeomAdaptor_Curve.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Plane.hxx>
#include <Geom_Surface.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Vertex.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>

#include <algorithm>
#include <limits>
#include <memory>

#include "core/error.h"
#include "geometry/occ_solid.h"

namespace mhx::geometry {

namespace {
gp_Pnt pnt(const Vec3& v) { return gp_Pnt(v.x(), v.y(), v.z()); }
Vec3 vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
}  // namespace

/// Exact in/out for a planar face from its wires in (u, v). A uniform grid answers for cells the
/// wires do not come near; elsewhere the even-odd rule over the wire chords of the point's grid
/// row decides. That is exact next to straight edges, and next to curved ones farther from the
/// chords than their sag; points within that band (`Unknown`) are left to OpenCASCADE.
class PlanarFaceClassifier {
 public:
  enum State : char { Out = 0, In = 1, Unknown = 2 };
  struct Segment {
    gp_Pnt2d a, b;
    double band;    ///< within this distance OCCT decides: the edge tolerance, or the sag on arcs
    bool straight;  ///< the chord is the edge itself
  };
  /// nullptr when the wires' sag bands are too wide for the grid (then OCCT decides everything).
  static std::shared_ptr<const PlanarFaceClassifier> make(const std::vector<std::vector<Segment>>& loops, double on_tol,
                                                          double pad) {
    auto c = std::make_shared<PlanarFaceClassifier>();
    return c->build(loops, on_tol, pad) ? c : nullptr;
  }

  State classify(double u, double v) const {
    const int x = cell(u, u0_, du_), y = cell(v, v0_, dv_);
    if (x < 0 || y < 0 || x >= kN || y >= kN) return Out;
    const int c = x * kN + y;
    if (state_[c] != Unknown) return static_cast<State>(state_[c]);
    for (int k = near_begin_[c]; k < near_begin_[c + 1]; ++k) {
      const Segment& s = segments_[near_[k]];
      const double ex = s.b.X() - s.a.X(), ey = s.b.Y() - s.a.Y(), len2 = ex * ex + ey * ey;
      const double t = len2 > 0 ? std::clamp(((u - s.a.X()) * ex + (v - s.a.Y()) * ey) / len2, 0.0, 1.0) : 0.0;
      const double d = std::hypot(u - (s.a.X() + t * ex), v - (s.a.Y() + t * ey));
      if (s.straight && d <= on_tol_) return In;  // on a straight edge: not outside, as OCCT says
      if (d <= s.band) return Unknown;            // next to the border: OCCT decides
    }
    return even_odd(u, v, y) ? In : Out;
  }

 private:
  static constexpr int kN = 96;
  static int cell(double t, double t0, double dt) { return static_cast<int>(std::floor((t - t0) / dt)); }

  /// Even-odd rule with a ray towards +u, over the chords whose v-range overlaps row y.
  bool even_odd(double u, double v, int y) const {
    bool inside = false;
    for (int k = row_begin_[y]; k < row_begin_[y + 1]; ++k) {
      const Segment& s = segments_[row_[k]];
      const double ax = s.a.X(), ay = s.a.Y(), bx = s.b.X(), by = s.b.Y();
      if ((ay > v) != (by > v) && u < (bx - ax) * (v - ay) / (by - ay) + ax) inside = !inside;
    }
    return inside;
  }

  bool build(const std::vector<std::vector<Segment>>& loops, double on_tol, double pad) {
    on_tol_ = on_tol;
    for (const auto& l : loops) segments_.insert(segments_.end(), l.begin(), l.end());
    if (segments_.empty()) return false;
    u0_ = v0_ = 1e300;
    double u1 = -1e300, v1 = -1e300, band = on_tol;
    for (const auto& s : segments_) {
      for (const gp_Pnt2d& p : {s.a, s.b})
        u0_ = std::min(u0_, p.X()), v0_ = std::min(v0_, p.Y()), u1 = std::max(u1, p.X()), v1 = std::max(v1, p.Y());
      band = std::max(band, s.band);
    }
    pad += band;  // arcs bulge past their chords by up to their sag
    u0_ -= pad, v0_ -= pad, u1 += pad, v1 += pad;
    du_ = (u1 - u0_) / kN, dv_ = (v1 - v0_) / kN;
    // Cells within `reach` cells of a chord hold it in their near list; the rest see no wire.
    const int reach = 1 + static_cast<int>(std::ceil(band / std::min(du_, dv_)));
    if (reach > 4) return false;
    std::vector<std::vector<int>> near(kN * kN), rows(kN);
    for (int i = 0; i < static_cast<int>(segments_.size()); ++i) {
      const Segment& s = segments_[i];
      const int ya = std::clamp(cell(std::min(s.a.Y(), s.b.Y()), v0_, dv_), 0, kN - 1);
      const int yb = std::clamp(cell(std::max(s.a.Y(), s.b.Y()), v0_, dv_), 0, kN - 1);
      for (int y = ya; y <= yb; ++y) rows[y].push_back(i);
      const double ex = s.b.X() - s.a.X(), ey = s.b.Y() - s.a.Y();
      const int steps = 2 + static_cast<int>(4 * std::max(std::abs(ex) / du_, std::abs(ey) / dv_));
      for (int k = 0; k <= steps; ++k) {
        const double t = static_cast<double>(k) / steps;
        const int cu = cell(s.a.X() + t * ex, u0_, du_), cv = cell(s.a.Y() + t * ey, v0_, dv_);
        for (int x = cu - reach; x <= cu + reach; ++x)
          for (int y = cv - reach; y <= cv + reach; ++y)
            if (x >= 0 && y >= 0 && x < kN && y < kN && (near[x * kN + y].empty() || near[x * kN + y].back() != i))
              near[x * kN + y].push_back(i);
      }
    }
    row_begin_.assign(1, 0);
    for (const auto& r : rows) row_.insert(row_.end(), r.begin(), r.end()), row_begin_.push_back(static_cast<int>(row_.size()));
    near_begin_.assign(1, 0);
    state_.assign(kN * kN, Unknown);
    for (int c = 0; c < kN * kN; ++c) {
      near_.insert(near_.end(), near[c].begin(), near[c].end());
      near_begin_.push_back(static_cast<int>(near_.size()));
      if (near[c].empty()) {
        const int x = c / kN, y = c % kN;
        state_[c] = even_odd(u0_ + (x + 0.5) * du_, v0_ + (y + 0.5) * dv_, y) ? In : Out;
      }
    }
    return true;
  }

  std::vector<Segment> segments_;
  std::vector<int> row_, row_begin_;    ///< chords per grid row (v band), CSR
  std::vector<int> near_, near_begin_;  ///< chords near each cell, CSR
  std::vector<char> state_;             ///< In / Out for cells no chord comes near, else Unknown
  double u0_ = 0, v0_ = 0, du_ = 1, dv_ = 1, on_tol_ = 0;
};

struct FaceQuery {
  TopoDS_Face face;
  Handle(Geom_Surface) surface;
  bool plane = false;
  gp_Pln pln;
  std::unique_ptr<GeomAPI_ProjectPointOnSurf> projector;
  std::unique_ptr<BRepTopAdaptor_FClass2d> classifier;
  std::unique_ptr<BRepGProp_Face> normals;  ///< outward normals (face orientation applied)
  gp_Dir plane_normal;                      ///< outward normal, planes only
  std::shared_ptr<const PlanarFaceClassifier> planar;  ///< fast in/out for planes (shared by clones)
  bool outside(double u, double v) const {
    if (planar) {
      switch (planar->classify(u, v)) {
        case PlanarFaceClassifier::In: return false;
        case PlanarFaceClassifier::Out: return true;
        default: break;
      }
    }
    return classifier->Perform(gp_Pnt2d(u, v)) == TopAbs_OUT;
  }
};

struct EdgeQuery {
  TopoDS_Edge edge;
  Handle(Geom_Curve) curve;
  double first = 0, last = 0;
  std::unique_ptr<GeomAPI_ProjectPointOnCurve> projector;
};

struct ExactGeometryImpl {
  TopoDS_Shape solid;
  TopoDS_Compound boundary;  ///< all faces, for whole-boundary distances
  std::vector<FaceQuery> faces;
  std::vector<EdgeQuery> edges;
  std::vector<TopoDS_Vertex> vertices;
  double tol2d = 1e-9;
  BRepExtrema_DistShapeShape boundary_distance;  ///< boundary loaded once; S1 set per query
  std::vector<Box3> face_boxes, edge_boxes;
  std::vector<Vec3> vertex_points;
};

namespace {
double box_distance(const Box3& b, const Vec3& p) { return (p - p.cwiseMax(b.min()).cwiseMin(b.max())).norm(); }
}  // namespace

namespace {
using Piece = std::vector<PlanarFaceClassifier::Segment>;

Piece reversed(const Piece& p) {
  Piece r;
  for (auto it = p.rbegin(); it != p.rend(); ++it) r.push_back({it->b, it->a, it->band, it->straight});
  return r;
}

/// Chains open 2D pieces (one per edge) into closed loops by matching end points; empty if they
/// don't all close up.
std::vector<Piece> chain_pieces(const std::vector<Piece>& pieces, double tol) {
  std::vector<Piece> loops;
  std::vector<char> used(pieces.size(), 0);
  for (size_t s = 0; s < pieces.size(); ++s) {
    if (used[s]) continue;
    used[s] = 1;
    Piece loop = pieces[s];
    while (loop.front().a.Distance(loop.back().b) > tol) {
      bool found = false;
      for (size_t k = 0; k < pieces.size() && !found; ++k) {
        if (used[k]) continue;
        Piece next;
        if (pieces[k].front().a.Distance(loop.back().b) <= tol) next = pieces[k];
        else if (pieces[k].back().b.Distance(loop.back().b) <= tol) next = reversed(pieces[k]);
        else continue;
        // Both pieces must use the very same joint, or the even-odd rule miscounts rays through it.
        next.front().a = loop.back().b;
        loop.insert(loop.end(), next.begin(), next.end());
        used[k] = found = true;
      }
      if (!found) return {};
    }
    loop.back().b = loop.front().a;
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}
}  // namespace

std::unique_ptr<ExactGeometry> ExactGeometry::clone() const {
  return std::unique_ptr<ExactGeometry>(new ExactGeometry(solid_, *model_, options_, impl_.get()));
}

ExactGeometry::ExactGeometry(const Solid& solid, const BoundaryModel& model, const ExactGeometryOptions& options)
    : ExactGeometry(solid, model, options, nullptr) {}

ExactGeometry::ExactGeometry(const Solid& solid, const BoundaryModel& model, const ExactGeometryOptions& options,
                             const ExactGeometryImpl* share)
    : impl_(std::make_unique<ExactGeometryImpl>()), solid_(solid), model_(&model), options_(options) {
  const TopoDS_Shape& shape = solid.impl().shape;
  impl_->solid = shape;
  TopTools_IndexedMapOfShape fmap, emap, vmap;
  TopExp::MapShapes(shape, TopAbs_FACE, fmap);
  TopExp::MapShapes(shape, TopAbs_EDGE, emap);
  TopExp::MapShapes(shape, TopAbs_VERTEX, vmap);
  if (fmap.Extent() != static_cast<int>(model.faces.size()) || emap.Extent() != static_cast<int>(model.edges.size()))
    throw StageError("geometry", "boundary model does not match the solid");
  impl_->edges.resize(emap.Extent());
  std::vector<double> edge_sag(emap.Extent(), 0.0);  ///< largest chord sag of the polyline; 0 for lines
  std::vector<double> edge_tol(emap.Extent(), 0.0);  ///< OCCT's tolerance of the edge
  for (int i = 1; i <= emap.Extent(); ++i) {
    EdgeQuery& q = impl_->edges[i - 1];
    q.edge = TopoDS::Edge(emap(i));
    edge_tol[i - 1] = BRep_Tool::Tolerance(q.edge);
    if (BRep_Tool::Degenerated(q.edge)) continue;
    q.curve = BRep_Tool::Curve(q.edge, q.first, q.last);
    if (q.curve.IsNull()) continue;
    q.projector = std::make_unique<GeomAPI_ProjectPointOnCurve>();
    q.projector->Init(q.curve, q.first, q.last);
    if (share || GeomAdaptor_Curve(q.curve).GetType() == GeomAbs_Line) continue;
    const auto& pl = model.edges[i - 1].polyline;
    for (size_t k = 0; k + 1 < pl.size(); ++k) {
      const Vec3 mid = 0.5 * (pl[k] + pl[k + 1]);
      q.projector->Perform(pnt(mid));
      edge_sag[i - 1] = std::max(edge_sag[i - 1], q.projector->NbPoints() > 0 ? q.projector->LowerDistance()
                                                                              : (pl[k + 1] - pl[k]).norm());
    }
  }
  BRep_Builder builder;
  builder.MakeCompound(impl_->boundary);
  impl_->faces.resize(fmap.Extent());
  for (int i = 1; i <= fmap.Extent(); ++i) {
    FaceQuery& q = impl_->faces[i - 1];
    q.face = TopoDS::Face(fmap(i));
    builder.Add(impl_->boundary, q.face);
    q.surface = BRep_Tool::Surface(q.face);
    double u0, u1, v0, v1;
    BRepTools::UVBounds(q.face, u0, u1, v0, v1);
    Handle(Geom_Plane) plane = Handle(Geom_Plane)::DownCast(q.surface);
    if (!plane.IsNull()) {
      q.plane = true;
      q.pln = plane->Pln();
    } else {
      q.projector = std::make_unique<GeomAPI_ProjectPointOnSurf>();
      const double du = 1e-6 * (u1 - u0), dv = 1e-6 * (v1 - v0);
      q.projector->Init(q.surface, u0 - du, u1 + du, v0 - dv, v1 + dv);
    }
    q.classifier = std::make_unique<BRepTopAdaptor_FClass2d>(q.face, 1e-9);
    q.normals = std::make_unique<BRepGProp_Face>(q.face);
    if (!q.plane) continue;
    gp_Pnt tmp;
    gp_Vec n;
    q.normals->Normal(0.5 * (u0 + u1), 0.5 * (v0 + v1), tmp, n);
    q.plane_normal = gp_Dir(n);
    if (share) {
      q.planar = share->faces[i - 1].planar;
      continue;
    }
    if (!options.planar_classifier) continue;
    // The face's wires in (u, v), from the edge polylines, chained into closed loops.
    std::vector<Piece> pieces;
    const double on_tol = 1e-9;  // the classifier's tolerance
    for (EdgeId e : model.faces[i - 1].edges) {
      const auto& pl = model.edges[e.index()].polyline;
      if (pl.size() < 2) continue;
      std::vector<gp_Pnt2d> uv;
      for (const auto& p : pl) {
        double u, v;
        ElSLib::Parameters(q.pln, pnt(p), u, v);
        uv.emplace_back(u, v);
      }
      const double sag = edge_sag[e.index()];
      // Within this band of a chord OCCT decides: on arcs, twice their sag; on every edge, twice
      // its tolerance, as imported edges and the face's pcurves may differ that much.
      const bool straight = sag == 0;
      const double band = std::max(2 * sag, 2 * edge_tol[e.index()] + 1e-12 * model.diagonal);
      Piece piece;
      for (size_t k = 0; k + 1 < uv.size(); ++k) piece.push_back({uv[k], uv[k + 1], band, straight});
      pieces.push_back(std::move(piece));
    }
    std::vector<Piece> wires = chain_pieces(pieces, 1e-9 * model.diagonal);
    if (!wires.empty()) q.planar = PlanarFaceClassifier::make(wires, on_tol, 1e-6 * model.diagonal);
  }
  for (int i = 1; i <= vmap.Extent(); ++i) impl_->vertices.push_back(TopoDS::Vertex(vmap(i)));
  impl_->boundary_distance.LoadS2(impl_->boundary);
  const double pad = 1e-9 * model.diagonal;
  for (const auto& f : model.faces) impl_->face_boxes.emplace_back(f.bbox.min().array() - pad, f.bbox.max().array() + pad);
  for (size_t i = 0; i < model.edges.size(); ++i) {
    const auto& e = model.edges[i];
    Box3 b;
    for (const auto& p : e.polyline) b.extend(p);
    // The polyline's chords may cut inside a curved edge: pad by the deflection they allow.
    const double sag = e.polyline.size() > 1 ? 0.5 * (e.polyline[1] - e.polyline[0]).norm() : 0.0;
    impl_->edge_boxes.emplace_back(b.min().array() - sag - pad, b.max().array() + sag + pad);
  }
  for (const auto& v : model.vertices) impl_->vertex_points.push_back(v.point);
}

double ExactGeometry::distance_to_boundary_fast(const Vec3& p) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& v : impl_->vertex_points) d = std::min(d, (p - v).norm());
  for (size_t f = 0; f < impl_->faces.size(); ++f) {
    if (box_distance(impl_->face_boxes[f], p) >= d) continue;
    if (const auto foot = project_to_face(FaceId(static_cast<int>(f)), p)) d = std::min(d, foot->distance);
  }
  for (size_t e = 0; e < impl_->edges.size(); ++e) {
    if (!impl_->edges[e].projector || box_distance(impl_->edge_boxes[e], p) >= d) continue;
    if (const auto foot = project_to_edge(EdgeId(static_cast<int>(e)), p)) d = std::min(d, foot->distance);
  }
  return d;
}

ExactGeometry::~ExactGeometry() = default;

std::optional<Foot> ExactGeometry::project_to_face(FaceId f, const Vec3& p) const {
  const FaceQuery& q = impl_->faces[f.index()];
  const gp_Pnt gp = pnt(p);
  std::optional<Foot> best;
  auto consider = [&](double u, double v, double d) {
    if (best && best->distance <= d) return;  // cheap test first: classification is the cost
    if (q.outside(u, v)) return;
    const Vec3 xv = vec(q.surface->Value(u, v));
    // Only a foot whose outward normal points away from p is a touching point from inside.
    gp_Vec n(q.plane_normal);
    if (!q.plane) {
      gp_Pnt tmp;
      q.normals->Normal(u, v, tmp, n);
    }
    const bool behind = d > 0 && n.Magnitude() > 0 && (p - xv).dot(Vec3(n.X(), n.Y(), n.Z())) > 0;
    best = Foot{xv, d, behind};
  };
  if (q.plane) {
    double u, v;
    ElSLib::Parameters(q.pln, gp, u, v);
    consider(u, v, std::abs(gp_Vec(q.pln.Location(), gp).Dot(gp_Vec(q.pln.Axis().Direction()))));
  } else {
    q.projector->Perform(gp);
    std::vector<std::pair<double, int>> order;  // nearest extrema first
    for (int k = 1; k <= q.projector->NbPoints(); ++k) order.emplace_back(q.projector->Distance(k), k);
    std::sort(order.begin(), order.end());
    for (const auto& [d, k] : order) {
      double u, v;
      q.projector->Parameters(k, u, v);
      consider(u, v, d);
    }
  }
  return best;
}

std::optional<Foot> ExactGeometry::project_to_edge(EdgeId e, const Vec3& p) const {
  const EdgeQuery& q = impl_->edges[e.index()];
  if (!q.projector) return std::nullopt;
  q.projector->Perform(pnt(p));
  std::optional<Foot> best;
  const double margin = 1e-9 * (q.last - q.first);
  for (int k = 1; k <= q.projector->NbPoints(); ++k) {
    const double t = q.projector->Parameter(k);
    if (t <= q.first + margin || t >= q.last - margin) continue;
    const double d = q.projector->Distance(k);
    if (!best || d < best->distance) best = Foot{vec(q.projector->Point(k)), d};
  }
  return best;
}

Vec3 ExactGeometry::face_normal(FaceId f, const Vec3& p) const {
  const FaceQuery& q = impl_->faces[f.index()];
  double u, v;
  if (q.plane) {
    ElSLib::Parameters(q.pln, pnt(p), u, v);
  } else {
    q.projector->Perform(pnt(p));
    if (q.projector->NbPoints() == 0) return Vec3::Zero();
    q.projector->LowerDistanceParameters(u, v);
  }
  gp_Pnt tmp;
  gp_Vec n;
  q.normals->Normal(u, v, tmp, n);
  const double len = n.Magnitude();
  return len > 0 ? Vec3(n.X() / len, n.Y() / len, n.Z() / len) : Vec3::Zero();
}

double ExactGeometry::distance_to_boundary(const Vec3& p) const {
  BRepExtrema_DistShapeShape& dss = impl_->boundary_distance;
  dss.LoadS1(BRepBuilderAPI_MakeVertex(pnt(p)).Vertex());
  if (!dss.Perform() || dss.NbSolution() == 0) return -1;
  return dss.Value();
}

double ExactGeometry::distance_to_entity(EntityRef entity, const Vec3& p) const {
  TopoDS_Shape target;
  switch (entity.kind) {
    case EntityKind::Face: target = impl_->faces[entity.index].face; break;
    case EntityKind::Edge: target = impl_->edges[entity.index].edge; break;
    case EntityKind::Vertex: target = impl_->vertices[entity.index]; break;
  }
  BRepExtrema_DistShapeShape dss(BRepBuilderAPI_MakeVertex(pnt(p)).Vertex(), target);
  if (!dss.IsDone() || dss.NbSolution() == 0) return -1;
  return dss.Value();
}

bool ExactGeometry::is_inside(const Vec3& p) const {
  BRepClass3d_SolidClassifier cls(impl_->solid, pnt(p), 1e-9);
  return cls.State() == TopAbs_IN;
}

}  // namespace mhx::geometry
