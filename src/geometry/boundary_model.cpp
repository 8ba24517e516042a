// Builds the BoundaryModel from an OpenCASCADE solid: ids from the shape maps, adjacency,
// convexity from the dihedral angle sampled along each edge, and a fine triangulation.
#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepGProp.hxx>
#include <BRepGProp_Face.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GCPnts_AbscissaPoint.hxx>
#include <GCPnts_UniformAbscissa.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom2d_Curve.hxx>
#include <Poly_Triangulation.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Vertex.hxx>

#include <cmath>

#include "core/error.h"
#include "geometry/occ_solid.h"

namespace mhx::geometry {

const char* to_string(SurfaceType t) {
  switch (t) {
    case SurfaceType::Plane: return "plane";
    case SurfaceType::Cylinder: return "cylinder";
    case SurfaceType::Cone: return "cone";
    case SurfaceType::Sphere: return "sphere";
    case SurfaceType::Torus: return "torus";
    case SurfaceType::Other: return "other";
  }
  return "other";
}

const char* to_string(Convexity c) {
  switch (c) {
    case Convexity::Convex: return "convex";
    case Convexity::Concave: return "concave";
    case Convexity::Smooth: return "smooth";
  }
  return "smooth";
}

int BoundaryModel::concave_edge_count() const {
  int n = 0;
  for (const auto& e : edges) n += (e.convexity == Convexity::Concave && !e.degenerate) ? 1 : 0;
  return n;
}

namespace {

Vec3 vec(const gp_Pnt& p) { return {p.X(), p.Y(), p.Z()}; }
Vec3 vec(const gp_Vec& p) { return {p.X(), p.Y(), p.Z()}; }

Box3 bbox_of(const TopoDS_Shape& s) {
  Bnd_Box b;
  BRepBndLib::AddOptimal(s, b, false, false);
  double x0, y0, z0, x1, y1, z1;
  b.Get(x0, y0, z0, x1, y1, z1);
  return Box3(Vec3(x0, y0, z0), Vec3(x1, y1, z1));
}

SurfaceType surface_type(const BRepAdaptor_Surface& s) {
  switch (s.GetType()) {
    case GeomAbs_Plane: return SurfaceType::Plane;
    case GeomAbs_Cylinder: return SurfaceType::Cylinder;
    case GeomAbs_Cone: return SurfaceType::Cone;
    case GeomAbs_Sphere: return SurfaceType::Sphere;
    case GeomAbs_Torus: return SurfaceType::Torus;
    default: return SurfaceType::Other;
  }
}

/// Outward unit normal of `face` at parameters (u, v) (face orientation accounted for).
Vec3 outward_normal(const TopoDS_Face& face, double u, double v) {
  BRepGProp_Face gf(face);
  gp_Pnt p;
  gp_Vec n;
  gf.Normal(u, v, p, n);
  const double len = n.Magnitude();
  return len > 0 ? Vec3(vec(n) / len) : Vec3::Zero();
}

/// UV of the edge point at parameter t on `face`, from the edge's curve on that face.
bool uv_on_face(const TopoDS_Edge& edge, const TopoDS_Face& face, double t, gp_Pnt2d& uv) {
  double f, l;
  Handle(Geom2d_Curve) pc = BRep_Tool::CurveOnSurface(edge, face, f, l);
  if (pc.IsNull()) return false;
  uv = pc->Value(t);
  return true;
}

/// Unit direction at edge point p, perpendicular to the edge tangent, pointing into `face`.
Vec3 into_face(const TopoDS_Face& face, const Vec3& n, const Vec3& tangent, const Vec3& p, double step) {
  Vec3 d = n.cross(tangent).normalized();
  Handle(Geom_Surface) surf = BRep_Tool::Surface(face);
  for (double sign : {1.0, -1.0}) {
    const Vec3 q = p + sign * step * d;
    GeomAPI_ProjectPointOnSurf proj(gp_Pnt(q.x(), q.y(), q.z()), surf);
    if (proj.NbPoints() == 0) continue;
    double u, v;
    proj.LowerDistanceParameters(u, v);
    BRepClass_FaceClassifier cls(face, gp_Pnt2d(u, v), 1e-9);
    if (cls.State() == TopAbs_IN) return sign * d;
  }
  return d;  // face too thin to tell at this step; keep the cross-product guess
}

struct EdgeShape {
  double dihedral = 180;
  Convexity convexity = Convexity::Smooth;
};

EdgeShape classify_edge(const TopoDS_Edge& edge, const TopoDS_Face& fa, const TopoDS_Face& fb, double smooth_deg,
                        double step) {
  BRepAdaptor_Curve curve(edge);
  const double t0 = curve.FirstParameter(), t1 = curve.LastParameter();
  constexpr int kSamples = 5;
  int convex = 0, concave = 0, smooth = 0;
  double dihedral_sum = 0;
  for (int k = 0; k < kSamples; ++k) {
    const double t = t0 + (k + 0.5) / kSamples * (t1 - t0);
    gp_Pnt pt;
    gp_Vec tan;
    curve.D1(t, pt, tan);
    gp_Pnt2d uva, uvb;
    if (!uv_on_face(edge, fa, t, uva) || !uv_on_face(edge, fb, t, uvb) || tan.Magnitude() < 1e-14) continue;
    const Vec3 na = outward_normal(fa, uva.X(), uva.Y()), nb = outward_normal(fb, uvb.X(), uvb.Y());
    const double angle = std::acos(std::clamp(na.dot(nb), -1.0, 1.0)) * 180 / M_PI;
    if (angle < smooth_deg) {
      ++smooth;
      dihedral_sum += 180;
      continue;
    }
    const Vec3 da = into_face(fa, na, vec(tan).normalized(), vec(pt), step);
    if (da.dot(nb) > 0) {
      ++concave;
      dihedral_sum += 180 + angle;
    } else {
      ++convex;
      dihedral_sum += 180 - angle;
    }
  }
  EdgeShape out;
  const int n = convex + concave + smooth;
  if (n == 0) return out;
  out.dihedral = dihedral_sum / n;
  if (smooth >= convex && smooth >= concave) out.convexity = Convexity::Smooth;
  else out.convexity = concave > convex ? Convexity::Concave : Convexity::Convex;
  return out;
}

}  // namespace

BoundaryModel build_boundary_model(const Solid& solid, const BoundaryParams& params) {
  const TopoDS_Shape& shape = solid.impl().shape;
  BoundaryModel model;
  model.name = solid.name;
  model.bbox = bbox_of(shape);
  model.diagonal = model.bbox.diagonal().norm();
  model.equivalent_diagonal = equivalent_diagonal(solid);
  {
    // Adaptive integration (relative error 1e-7): the fixed-order one is off by up to 1 % on
    // B-spline faces, more than the mesh's volume may be.
    GProp_GProps props;
    BRepGProp::VolumeProperties(shape, props, 1e-7);
    model.volume = std::abs(props.Mass());
    GProp_GProps sprops;
    BRepGProp::SurfaceProperties(shape, sprops, 1e-7);
    model.area = sprops.Mass();
  }

  TopTools_IndexedMapOfShape fmap, emap, vmap;
  TopExp::MapShapes(shape, TopAbs_FACE, fmap);
  TopExp::MapShapes(shape, TopAbs_EDGE, emap);
  TopExp::MapShapes(shape, TopAbs_VERTEX, vmap);
  TopTools_IndexedDataMapOfShapeListOfShape edge_faces, vertex_edges;
  TopExp::MapShapesAndUniqueAncestors(shape, TopAbs_EDGE, TopAbs_FACE, edge_faces);
  TopExp::MapShapesAndUniqueAncestors(shape, TopAbs_VERTEX, TopAbs_EDGE, vertex_edges);

  model.faces.resize(fmap.Extent());
  model.edges.resize(emap.Extent());
  model.vertices.resize(vmap.Extent());

  for (int i = 1; i <= fmap.Extent(); ++i) {
    const TopoDS_Face& face = TopoDS::Face(fmap(i));
    BoundaryFace& bf = model.faces[i - 1];
    for (const auto& [named, name] : solid.impl().face_names)
      if (named.IsSame(face)) bf.name = name;
    BRepAdaptor_Surface surf(face);
    bf.type = surface_type(surf);
    GProp_GProps props;
    BRepGProp::SurfaceProperties(face, props);
    bf.area = props.Mass();
    bf.bbox = bbox_of(face);
    if (bf.type == SurfaceType::Plane) {
      const gp_Pln pl = surf.Plane();
      Vec3 n = vec(gp_Vec(pl.Axis().Direction()));
      if (face.Orientation() == TopAbs_REVERSED) n = -n;
      bf.plane_normal = n;
      bf.plane_point = vec(pl.Location());
    }
    TopTools_IndexedMapOfShape fe, fv, fw;
    TopExp::MapShapes(face, TopAbs_WIRE, fw);
    bf.loops = fw.Extent();
    TopExp::MapShapes(face, TopAbs_EDGE, fe);
    TopExp::MapShapes(face, TopAbs_VERTEX, fv);
    for (int k = 1; k <= fe.Extent(); ++k) bf.edges.emplace_back(emap.FindIndex(fe(k)) - 1);
    for (int k = 1; k <= fv.Extent(); ++k) bf.vertices.emplace_back(vmap.FindIndex(fv(k)) - 1);
  }

  for (int i = 1; i <= vmap.Extent(); ++i) {
    model.vertices[i - 1].point = vec(BRep_Tool::Pnt(TopoDS::Vertex(vmap(i))));
  }

  const double step = 1e-4 * model.diagonal;
  const double spacing = std::max(params.edge_spacing * model.diagonal, 1e-9);
  for (int i = 1; i <= emap.Extent(); ++i) {
    const TopoDS_Edge& edge = TopoDS::Edge(emap(i));
    BoundaryEdge& be = model.edges[i - 1];
    be.degenerate = BRep_Tool::Degenerated(edge);
    TopoDS_Vertex v0, v1;
    TopExp::Vertices(edge, v0, v1, false);
    if (!v0.IsNull()) be.vertices[0] = VertexId(vmap.FindIndex(v0) - 1);
    if (!v1.IsNull()) be.vertices[1] = VertexId(vmap.FindIndex(v1) - 1);
    const int ei = edge_faces.FindIndex(edge);
    std::vector<TopoDS_Face> faces;
    if (ei > 0)
      for (const auto& f : edge_faces(ei)) faces.push_back(TopoDS::Face(f));
    if (!faces.empty()) be.faces[0] = FaceId(fmap.FindIndex(faces[0]) - 1);
    if (faces.size() > 1) be.faces[1] = FaceId(fmap.FindIndex(faces[1]) - 1);
    if (be.degenerate) continue;
    BRepAdaptor_Curve curve(edge);
    be.length = GCPnts_AbscissaPoint::Length(curve);
    const double t0 = curve.FirstParameter(), t1 = curve.LastParameter();
    const int n = std::max(2, static_cast<int>(std::ceil(be.length / spacing)) + 1);
    GCPnts_UniformAbscissa uni(curve, n, t0, t1);
    if (uni.IsDone() && uni.NbPoints() >= 2) {
      for (int k = 1; k <= uni.NbPoints(); ++k) be.polyline.push_back(vec(curve.Value(uni.Parameter(k))));
    } else {
      for (int k = 0; k < n; ++k) be.polyline.push_back(vec(curve.Value(t0 + (t1 - t0) * k / (n - 1))));
    }
    if (faces.size() == 1 || (faces.size() == 2 && faces[0].IsSame(faces[1]))) {
      be.seam = true;
      be.faces[1] = be.faces[0];
      be.convexity = Convexity::Smooth;
      continue;
    }
    if (faces.size() == 2) {
      const EdgeShape es = classify_edge(edge, faces[0], faces[1], params.smooth_angle_deg, step);
      be.convexity = es.convexity;
      be.dihedral_deg = es.dihedral;
    }
  }

  for (int i = 1; i <= vmap.Extent(); ++i) {
    BoundaryVertex& bv = model.vertices[i - 1];
    const int vi = vertex_edges.FindIndex(vmap(i));
    if (vi > 0)
      for (const auto& e : vertex_edges(vi)) {
        const EdgeId id(emap.FindIndex(e) - 1);
        if (!model.edges[id.index()].degenerate) bv.edges.push_back(id);
      }
    int concave = 0, convex = 0;
    for (EdgeId e : bv.edges) {
      const auto& be = model.edges[e.index()];
      concave += be.convexity == Convexity::Concave;
      convex += be.convexity == Convexity::Convex;
      for (FaceId f : be.faces)
        if (f.valid() && std::find(bv.faces.begin(), bv.faces.end(), f) == bv.faces.end()) bv.faces.push_back(f);
    }
    bv.concave_corner = concave >= 2 && convex == 0;
  }

  // Triangulation, per face, outward orientation.
  BRepMesh_IncrementalMesh mesher(shape, params.mesh_deflection * model.diagonal, false, 0.25, false);
  for (int i = 1; i <= fmap.Extent(); ++i) {
    const TopoDS_Face& face = TopoDS::Face(fmap(i));
    TopLoc_Location loc;
    Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, loc);
    if (tri.IsNull()) throw StageError("geometry", "could not triangulate face " + std::to_string(i - 1));
    const int base = static_cast<int>(model.mesh.points.size());
    for (int k = 1; k <= tri->NbNodes(); ++k) model.mesh.points.push_back(vec(tri->Node(k).Transformed(loc.Transformation())));
    const bool reversed = face.Orientation() == TopAbs_REVERSED;
    for (int k = 1; k <= tri->NbTriangles(); ++k) {
      int a, b, c;
      tri->Triangle(k).Get(a, b, c);
      if (reversed) std::swap(b, c);
      model.mesh.triangles.push_back({base + a - 1, base + b - 1, base + c - 1});
      model.mesh.triangle_face.emplace_back(i - 1);
    }
  }
  return model;
}

}  // namespace mhx::geometry
