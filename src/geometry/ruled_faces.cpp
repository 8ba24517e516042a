// Ruled OpenCASCADE faces between pairs of polylines.
#include "geometry/ruled_faces.h"

#include "geometry/occ_faces.h"
#include "geometry/occ_solid.h"

#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <gp_Pln.hxx>
#include <Eigen/Eigenvalues>
#include <array>
#include <map>
#include <tuple>
#include <BRepCheck_Analyzer.hxx>
#include <BRepFill.hxx>
#include <BRepGProp.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Geom_Plane.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_PointsToBSpline.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array1OfPnt.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <algorithm>
#include <stdexcept>

namespace mhx::geometry {

FaceSet::FaceSet() : impl_(std::make_shared<FaceSetImpl>()) {}
FaceSet::FaceSet(std::shared_ptr<const FaceSetImpl> impl) : impl_(std::move(impl)) {}
std::size_t FaceSet::size() const { return impl_->faces.size(); }
int FaceSet::id(std::size_t i) const { return impl_->ids[i]; }
int FaceSet::strip(std::size_t i) const { return impl_->strips[i]; }

int FaceSet::invalid() const {
  int bad = 0;
  for (const auto& f : impl_->faces) bad += !BRepCheck_Analyzer(f).IsValid();
  return bad;
}

int FaceSet::planar() const {
  int n = 0;
  for (const auto& f : impl_->faces) {
    TopLoc_Location loc;
    n += !BRep_Tool::Surface(f, loc).IsNull() && BRep_Tool::Surface(f, loc)->IsKind(STANDARD_TYPE(Geom_Plane));
  }
  return n;
}

double FaceSet::area() const {
  double a = 0;
  for (const auto& f : impl_->faces) {
    GProp_GProps props;
    BRepGProp::SurfaceProperties(f, props);
    a += props.Mass();
  }
  return a;
}

void FaceSet::write_brep(const std::filesystem::path& path, const Normalisation& to_model) const {
  BRep_Builder builder;
  TopoDS_Compound compound;
  builder.MakeCompound(compound);
  for (const auto& f : impl_->faces) builder.Add(compound, f);
  if (!BRepTools::Write(in_model_units(compound, to_model), path.string().c_str())) throw std::runtime_error("cannot write " + path.string());
}

namespace {

/// A B-spline edge through the polyline at the given parameters; null if it gives none.
TopoDS_Edge spline_edge(const std::vector<Eigen::Vector3d>& pts, const TColStd_Array1OfReal& params, double tol) {
  TColgp_Array1OfPnt arr(1, static_cast<int>(pts.size()));
  double extent = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    arr.SetValue(static_cast<int>(i) + 1, gp_Pnt(pts[i].x(), pts[i].y(), pts[i].z()));
    if (i > 0) extent = std::max(extent, (pts[i] - pts[0]).norm());
  }
  if (!(extent > tol)) return {};  // a point, not a curve
  // Degree 1 through every point: no overshoot where a boundary line moves fast while its
  // medial line moves slowly; the ruled face between two such curves with the same knots is
  // the strip's bilinear quads.
  GeomAPI_PointsToBSpline fit(arr, params, 1, 1, GeomAbs_C0, tol);
  if (!fit.IsDone()) return {};
  BRepBuilderAPI_MakeEdge edge(fit.Curve());
  return edge.IsDone() ? edge.Edge() : TopoDS_Edge();
}

}  // namespace

namespace {

/// Marks the points of pts[first..last] that Douglas–Peucker keeps at tolerance tol.
void douglas_peucker(const std::vector<Eigen::Vector3d>& pts, size_t first, size_t last, double tol,
                     std::vector<char>& keep) {
  if (last <= first + 1) return;
  const Eigen::Vector3d a = pts[first], d = pts[last] - a;
  const double len2 = d.squaredNorm();
  double worst = -1;
  size_t at = first;
  for (size_t i = first + 1; i < last; ++i) {
    const double t = len2 > 0 ? std::clamp((pts[i] - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (pts[i] - (a + t * d)).norm();
    if (dist > worst) worst = dist, at = i;
  }
  if (worst <= tol) return;
  keep[at] = 1;
  douglas_peucker(pts, first, at, tol, keep);
  douglas_peucker(pts, at, last, tol, keep);
}

}  // namespace

std::vector<RuledStrip> merge_flat_pairs(const std::vector<RuledStrip>& strips, double tol) {
  std::vector<char> used(strips.size(), 0);
  std::vector<RuledStrip> out;
  for (size_t i = 0; i < strips.size(); ++i) {
    if (used[i]) continue;
    const auto& si = strips[i];
    for (size_t j = i + 1; j < strips.size() && !used[i]; ++j) {
      const auto& sj = strips[j];
      if (used[j] || sj.id != si.id || sj.a != si.a || sj.b.size() != si.b.size() || si.a.size() < 2) continue;
      bool flat = true;
      for (size_t k = 0; k < si.a.size() && flat; ++k) {
        const Eigen::Vector3d d = sj.b[k] - si.b[k];
        const double len2 = d.squaredNorm();
        if (!(len2 > 0)) {
          flat = false;
          break;
        }
        const double t = (si.a[k] - si.b[k]).dot(d) / len2;
        flat = t > 0 && t < 1 && (si.a[k] - (si.b[k] + t * d)).norm() <= tol;
      }
      if (!flat) continue;
      used[i] = used[j] = 1;
      out.push_back({si.b, sj.b, si.id});
    }
    if (!used[i]) out.push_back(si);
  }
  return out;
}

std::vector<RuledStrip> simplify_strips(const std::vector<RuledStrip>& strips, double tol) {
  std::vector<std::vector<char>> keep(strips.size());
  for (size_t i = 0; i < strips.size(); ++i) {
    const auto& s = strips[i];
    keep[i].assign(s.a.size(), 0);
    if (s.a.empty() || s.a.size() != s.b.size()) continue;
    keep[i].front() = keep[i].back() = 1;
    douglas_peucker(s.a, 0, s.a.size() - 1, tol, keep[i]);
    douglas_peucker(s.b, 0, s.b.size() - 1, tol, keep[i]);
  }
  // Strips on the same medial polyline keep the union of their indices.
  for (size_t i = 0; i < strips.size(); ++i)
    for (size_t j = i + 1; j < strips.size(); ++j)
      if (strips[i].a == strips[j].a)
        for (size_t k = 0; k < keep[i].size(); ++k) keep[i][k] = keep[j][k] = keep[i][k] | keep[j][k];
  std::vector<RuledStrip> out;
  for (size_t i = 0; i < strips.size(); ++i) {
    RuledStrip r;
    r.id = strips[i].id;
    for (size_t k = 0; k < keep[i].size(); ++k)
      if (keep[i][k]) r.a.push_back(strips[i].a[k]), r.b.push_back(strips[i].b[k]);
    if (keep[i].empty()) r = strips[i];
    out.push_back(std::move(r));
  }
  return out;
}

namespace {

/// The plane through points (centre, unit normal) and their largest distance to it.
std::tuple<Eigen::Vector3d, Eigen::Vector3d, double> fit_plane(const std::vector<Eigen::Vector3d>& pts) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d n = eig.eigenvectors().col(0).normalized();
  double dev = 0;
  for (const auto& p : pts) dev = std::max(dev, std::abs((p - c).dot(n)));
  return {c, n, dev};
}

/// The plane through the line pq nearest to points (centre p, unit normal) and their largest
/// distance to it; the least-squares plane where p and q coincide.
std::tuple<Eigen::Vector3d, Eigen::Vector3d, double> fit_plane_through(const Eigen::Vector3d& p,
                                                                       const Eigen::Vector3d& q,
                                                                       const std::vector<Eigen::Vector3d>& pts) {
  const Eigen::Vector3d pq = q - p;
  double spread = 0;
  for (const auto& x : pts) spread = std::max(spread, (x - p).norm());
  if (!(pq.norm() > 1e-9 * spread)) return fit_plane(pts);
  const Eigen::Vector3d d = pq.normalized();
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (const auto& x : pts) {
    const Eigen::Vector3d r = (x - p) - (x - p).dot(d) * d;
    m += r * r.transpose();
  }
  m += (1 + m.trace()) * d * d.transpose();  // d itself is never the normal
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
  const Eigen::Vector3d n = eig.eigenvectors().col(0).normalized();
  double dev = 0;
  for (const auto& x : pts) dev = std::max(dev, std::abs((x - p).dot(n)));
  return {p, n, dev};
}

/// A planar face bounded by the polygon a[0..n], b[n..0] (repeated points skipped); null if none.
TopoDS_Face planar_strip(const RuledStrip& s, const Eigen::Vector3d& c, const Eigen::Vector3d& n, double tol) {
  std::vector<Eigen::Vector3d> ring;
  auto add = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d q = p - (p - c).dot(n) * n;
    if (ring.empty() || (ring.back() - q).norm() > tol) ring.push_back(q);
  };
  for (const auto& p : s.a) add(p);
  for (auto it = s.b.rbegin(); it != s.b.rend(); ++it) add(*it);
  while (ring.size() > 1 && (ring.back() - ring.front()).norm() <= tol) ring.pop_back();
  if (ring.size() < 3) return {};
  BRepBuilderAPI_MakePolygon poly;
  for (const auto& q : ring) poly.Add(gp_Pnt(q.x(), q.y(), q.z()));
  poly.Close();
  if (!poly.IsDone()) return {};
  const gp_Pln plane(gp_Pnt(c.x(), c.y(), c.z()), gp_Dir(n.x(), n.y(), n.z()));
  BRepBuilderAPI_MakeFace mf(plane, poly.Wire(), true);
  if (!mf.IsDone()) return {};
  const TopoDS_Face f = mf.Face();
  return BRepCheck_Analyzer(f).IsValid() ? f : TopoDS_Face();
}

}  // namespace

FaceSet make_ruled_faces(const std::vector<RuledStrip>& strips, int* skipped, double planar_tol) {
  auto impl = std::make_shared<FaceSetImpl>();
  int skip = 0;
  // Planar groups first: every strip of a coplanar id becomes a polygon on the one plane.
  std::vector<char> done(strips.size(), 0);
  // Where the projection onto its plane took each point of a planar face, and whether that
  // is one place (the planar faces sharing it agree).
  auto key = [](const Eigen::Vector3d& x) { return std::array<double, 3>{x.x(), x.y(), x.z()}; };
  std::map<std::array<double, 3>, std::pair<Eigen::Vector3d, bool>> moved;
  if (planar_tol > 0) {
    std::map<int, std::vector<size_t>> by_id;
    for (size_t i = 0; i < strips.size(); ++i) by_id[strips[i].id].push_back(i);
    for (const auto& [id, members] : by_id) {
      std::vector<Eigen::Vector3d> pts;
      for (size_t i : members) pts.insert(pts.end(), strips[i].a.begin(), strips[i].a.end()),
                                pts.insert(pts.end(), strips[i].b.begin(), strips[i].b.end());
      if (pts.size() < 3) continue;
      // The plane keeps the two ends of the medial line farthest apart where they are if it
      // can: other partition surfaces end there (at a singular point, on another line), and
      // projecting them would open a gap of up to the tolerance.
      std::vector<Eigen::Vector3d> ends;
      for (size_t i : members)
        if (!strips[i].a.empty()) ends.push_back(strips[i].a.front()), ends.push_back(strips[i].a.back());
      if (ends.empty()) continue;
      Eigen::Vector3d e0 = ends.front(), e1 = e0;
      double far = -1;
      for (size_t i = 0; i < ends.size(); ++i)
        for (size_t j = i + 1; j < ends.size(); ++j)
          if ((ends[i] - ends[j]).squaredNorm() > far) far = (ends[i] - ends[j]).squaredNorm(), e0 = ends[i], e1 = ends[j];
      auto [c, n, dev] = fit_plane_through(e0, e1, pts);
      if (dev > planar_tol) std::tie(c, n, dev) = fit_plane(pts);  // nearly planar about another line
      if (dev > planar_tol) continue;
      std::vector<TopoDS_Face> faces;
      for (size_t i : members) {
        try {
          faces.push_back(planar_strip(strips[i], c, n, 1e-9 + 1e-6 * planar_tol));
        } catch (const Standard_Failure&) {
          faces.emplace_back();
        }
      }
      // All or nothing per id, so that an id's faces are all on its plane.
      if (std::any_of(faces.begin(), faces.end(), [](const TopoDS_Face& f) { return f.IsNull(); })) continue;
      for (size_t k = 0; k < members.size(); ++k) {
        impl->faces.push_back(faces[k]);
        impl->ids.push_back(id);
        impl->strips.push_back(static_cast<int>(members[k]));
        done[members[k]] = 1;
        for (const auto* line : {&strips[members[k]].a, &strips[members[k]].b})
          for (const auto& x : *line) {
            const Eigen::Vector3d to = x - (x - c).dot(n) * n;
            const auto [it, fresh] = moved.emplace(key(x), std::make_pair(to, true));
            // Two planes that take a shared point to different places: it stays.
            if (!fresh && (it->second.first - to).norm() > 1e-9 * (1 + x.norm())) it->second.second = false;
          }
      }
    }
  }
  for (size_t si = 0; si < strips.size(); ++si) {
    if (done[si]) continue;
    // Points it shares with planar faces (where lines meet) move with them.
    RuledStrip s = strips[si];
    for (auto* line : {&s.a, &s.b})
      for (auto& x : *line)
        if (const auto it = moved.find(key(x)); it != moved.end() && it->second.second) x = it->second.first;
    if (s.a.size() < 2 || s.a.size() != s.b.size()) {
      ++skip;
      continue;
    }
    // A fan: the boundary line is a point to within the tolerance (the strip of a medial line
    // onto a concave edge or corner that its balls all touch at one place). A ruled face
    // there has an edge shorter than the splitter's fuzzy value, and the regions cut by it
    // come out invalid; it is made of the planar triangles from the medial line's segments
    // to the apex (the middle of the boundary line) instead.
    if (planar_tol > 0) {
      double span = 0;
      for (const auto& x : s.b) span = std::max(span, (x - s.b.front()).norm());
      if (span <= planar_tol) {
        const Eigen::Vector3d apex = 0.5 * (s.b.front() + s.b.back());
        std::vector<TopoDS_Face> fan;
        bool ok = true;
        for (size_t i = 0; i + 1 < s.a.size() && ok; ++i) {
          const Eigen::Vector3d n = (s.a[i + 1] - s.a[i]).cross(apex - s.a[i]);
          if (!(n.norm() > 1e-12 * (1 + (s.a[i + 1] - s.a[i]).squaredNorm()))) continue;  // collinear: no area
          RuledStrip tri;
          tri.a = {s.a[i], s.a[i + 1]};
          tri.b = {apex, apex};
          try {
            fan.push_back(planar_strip(tri, s.a[i], n.normalized(), 1e-9 + 1e-6 * planar_tol));
          } catch (const Standard_Failure&) {
            fan.emplace_back();
          }
          ok = !fan.back().IsNull();
        }
        if (ok && !fan.empty()) {
          for (const auto& f : fan) {
            impl->faces.push_back(f);
            impl->ids.push_back(s.id);
            impl->strips.push_back(static_cast<int>(si));
          }
          continue;
        }
      }
    }
    // Both curves take the medial line's chord-length parameters, so that the rulings join
    // corresponding points (a boundary line may stand still where the medial line moves).
    double length = 0;
    for (size_t i = 1; i < s.a.size(); ++i) length += (s.a[i] - s.a[i - 1]).norm();
    const double tol = std::max(1e-9, 1e-6 * length);
    if (!(length > tol)) {
      ++skip;
      continue;
    }
    TColStd_Array1OfReal params(1, static_cast<int>(s.a.size()));
    double t = 0;
    for (size_t i = 0; i < s.a.size(); ++i) {
      if (i > 0) t += std::max((s.a[i] - s.a[i - 1]).norm() / length, 1e-9);
      params.SetValue(static_cast<int>(i) + 1, t);
    }
    try {
      const TopoDS_Edge ea = spline_edge(s.a, params, tol), eb = spline_edge(s.b, params, tol);
      if (ea.IsNull() || eb.IsNull()) {
        ++skip;
        continue;
      }
      const TopoDS_Face f = BRepFill::Face(ea, eb);
      if (f.IsNull()) {
        ++skip;
        continue;
      }
      impl->faces.push_back(f);
      impl->ids.push_back(s.id);
      impl->strips.push_back(static_cast<int>(si));
    } catch (const Standard_Failure&) {
      ++skip;
    }
  }
  if (skipped) *skipped = skip;
  return FaceSet(impl);
}

}  // namespace mhx::geometry
