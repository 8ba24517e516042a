// canonical.h: B-spline copies (BRepBuilderAPI_NurbsConvert) of solids with analytic faces go back
// to planes, cylinders, cones, spheres and tori with the solid otherwise unchanged (valid, same
// volume, area, topology and outward normals), at any model size; free-form faces stay B-splines.
#include "geometry/canonical.h"

#include <gtest/gtest.h>

#include <BRepAdaptor_Surface.hxx>
#include <BRepAlgoAPI_Common.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_GTransform.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_NurbsConvert.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepClass_FaceClassifier.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepGProp.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_ProjectPointOnSurf.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_BezierSurface.hxx>
#include <ShapeCustom.hxx>
#include <ShapeCustom_RestrictionParameters.hxx>
#include <TColStd_Array1OfInteger.hxx>
#include <TColStd_Array1OfReal.hxx>
#include <TColgp_Array2OfPnt.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <gp_Ax2.hxx>
#include <gp_GTrsf.hxx>
#include <gp_Trsf.hxx>
#include <string>
#include <utility>
#include <vector>

#include "geometry/geometry.h"
#include "geometry/occ_solid.h"
#include "test_support.h"

using namespace mhx::geometry;

namespace {

/// The faces of `s` per kind of surface, as BRepAdaptor_Surface tells them.
Recognised kinds_of(const TopoDS_Shape& s) {
  Recognised r;
  for (TopExp_Explorer ex(s, TopAbs_FACE); ex.More(); ex.Next()) {
    switch (BRepAdaptor_Surface(TopoDS::Face(ex.Current())).GetType()) {
      case GeomAbs_Plane:
        ++r.planes;
        break;
      case GeomAbs_Cylinder:
        ++r.cylinders;
        break;
      case GeomAbs_Cone:
        ++r.cones;
        break;
      case GeomAbs_Sphere:
        ++r.spheres;
        break;
      case GeomAbs_Torus:
        ++r.tori;
        break;
      default:
        break;
    }
  }
  return r;
}

void expect_counts(const Recognised& got, const Recognised& want, const std::string& what) {
  EXPECT_EQ(got.planes, want.planes) << what;
  EXPECT_EQ(got.cylinders, want.cylinders) << what;
  EXPECT_EQ(got.cones, want.cones) << what;
  EXPECT_EQ(got.spheres, want.spheres) << what;
  EXPECT_EQ(got.tori, want.tori) << what;
}

double diagonal(const TopoDS_Shape& s) {
  Bnd_Box box;
  BRepBndLib::Add(s, box);
  return std::sqrt(box.SquareExtent());
}

TopoDS_Shape scaled(const TopoDS_Shape& s, double factor) {
  gp_Trsf t;
  t.SetScale(gp::Origin(), factor);
  return BRepBuilderAPI_Transform(s, t, true).Shape();
}

TopoDS_Shape nurbs(const TopoDS_Shape& s) { return BRepBuilderAPI_NurbsConvert(s, true).Shape(); }

int count(const TopoDS_Shape& s, TopAbs_ShapeEnum type) {
  TopTools_IndexedMapOfShape map;
  TopExp::MapShapes(s, type, map);
  return map.Extent();
}

// Adaptive integration (relative error 1e-9): the fixed Gauss rule is off by up to 1 % on B-splines.
double volume(const TopoDS_Shape& s) {
  GProp_GProps props;
  BRepGProp::VolumeProperties(s, props, 1e-9, Standard_True);
  return props.Mass();
}

double area(const TopoDS_Shape& s) {
  GProp_GProps props;
  BRepGProp::SurfaceProperties(s, props, 1e-9);
  return props.Mass();
}

double largest_edge_tolerance(const TopoDS_Shape& s) {
  double largest = 0;
  for (TopExp_Explorer ex(s, TopAbs_EDGE); ex.More(); ex.Next()) {
    largest = std::max(largest, BRep_Tool::Tolerance(TopoDS::Edge(ex.Current())));
  }
  return largest;
}

/// A point inside `face`: the first point of a grid on its (u, v) box that the classifier puts in.
gp_Pnt inner_point(const TopoDS_Face& face) {
  double u1 = 0, u2 = 0, v1 = 0, v2 = 0;
  BRepTools::UVBounds(face, u1, u2, v1, v2);
  const BRepAdaptor_Surface s(face);
  for (int i = 1; i < 10; ++i) {
    for (int j = 1; j < 10; ++j) {
      const gp_Pnt2d uv(u1 + (u2 - u1) * (i * 0.1 + 0.03), v1 + (v2 - v1) * (j * 0.1 + 0.03));
      if (BRepClass_FaceClassifier(face, uv, 1e-9).State() == TopAbs_IN) return s.Value(uv.X(), uv.Y());
    }
  }
  ADD_FAILURE() << "no point inside a face";
  return s.Value(u1, v1);
}

/// Outward normal of `face` at its point nearest `p`.
gp_Dir outward_normal(const TopoDS_Face& face, const gp_Pnt& p) {
  GeomAPI_ProjectPointOnSurf projection(p, BRep_Tool::Surface(face));
  double u = 0, v = 0;
  projection.LowerDistanceParameters(u, v);
  gp_Pnt q;
  gp_Vec du, dv;
  BRepAdaptor_Surface(face, false).D1(u, v, q, du, dv);
  const gp_Dir n(du.Crossed(dv));
  return face.Orientation() == TopAbs_REVERSED ? n.Reversed() : n;
}

/// Expects `after` to be `before` with the same kinds of surfaces face by face: valid, with the
/// same volume and area (1e-6 relative), topology counts and outward normals.
void expect_same_solid(const TopoDS_Shape& before, const TopoDS_Shape& after, const std::string& what) {
  EXPECT_TRUE(BRepCheck_Analyzer(after).IsValid()) << what;
  EXPECT_NEAR(volume(after) / volume(before), 1, 1e-6) << what;
  EXPECT_NEAR(area(after) / area(before), 1, 1e-6) << what;
  for (const auto type : {TopAbs_FACE, TopAbs_EDGE, TopAbs_VERTEX}) {
    EXPECT_EQ(count(after, type), count(before, type)) << what;
  }
  TopExp_Explorer a(before, TopAbs_FACE), b(after, TopAbs_FACE);
  for (int i = 0; a.More() && b.More(); a.Next(), b.Next(), ++i) {
    const TopoDS_Face& fa = TopoDS::Face(a.Current());
    const TopoDS_Face& fb = TopoDS::Face(b.Current());
    EXPECT_EQ(BRepAdaptor_Surface(fb).GetType(), BRepAdaptor_Surface(fa).GetType()) << what << ", face " << i;
    const gp_Pnt p = inner_point(fa);
    EXPECT_GT(outward_normal(fa, p).Dot(outward_normal(fb, p)), 0.999) << what << ", face " << i;
  }
}

/// Recognises `freeform`, a B-spline copy of `analytic`, with tolerance 1e-6 of its size, and
/// checks that everything `analytic` had came back.
void expect_recognised(const TopoDS_Shape& analytic, const TopoDS_Shape& freeform, const std::string& what) {
  ASSERT_EQ(kinds_of(freeform).total(), 0) << what;
  Recognised counts;
  const double tolerance = 1e-6 * diagonal(freeform);
  const TopoDS_Shape back = recognise_canonical_faces(freeform, tolerance, counts);
  expect_counts(counts, kinds_of(analytic), what);
  expect_same_solid(analytic, back, what);
  EXPECT_LE(largest_edge_tolerance(back), std::max(largest_edge_tolerance(freeform), tolerance)) << what;
}

void expect_round_trip(const TopoDS_Shape& analytic, const std::string& what) {
  expect_recognised(analytic, nurbs(analytic), what);
}

TopoDS_Shape sphere() { return BRepPrimAPI_MakeSphere(gp_Pnt(0, 0, 0), 2).Shape(); }

TopoDS_Shape box_with_hole() {
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(4, 3, 2).Shape();
  const TopoDS_Shape drill = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(2, 1.5, -1), gp::DZ()), 0.7, 4).Shape();
  return BRepAlgoAPI_Cut(box, drill).Shape();
}

/// A box with every edge rounded: planes, quarter cylinders and spherical corners.
TopoDS_Shape rounded_box() {
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(4, 3, 2).Shape();
  BRepFilletAPI_MakeFillet fillet(box);
  for (TopExp_Explorer ex(box, TopAbs_EDGE); ex.More(); ex.Next()) fillet.Add(0.4, TopoDS::Edge(ex.Current()));
  return fillet.Shape();
}

std::vector<std::pair<std::string, TopoDS_Shape>> primitives() {
  return {
      {"box", BRepPrimAPI_MakeBox(2, 3, 4).Shape()},
      {"cylinder", BRepPrimAPI_MakeCylinder(1, 2).Shape()},
      {"frustum", BRepPrimAPI_MakeCone(1, 0.5, 2).Shape()},
      {"cone", BRepPrimAPI_MakeCone(1, 0, 2).Shape()},
      {"sphere", BRepPrimAPI_MakeSphere(1).Shape()},
      {"torus", BRepPrimAPI_MakeTorus(2, 0.5).Shape()},
      {"box with a hole", box_with_hole()},
      {"cylinder sector", BRepPrimAPI_MakeCylinder(1, 2, 1.5).Shape()},
      {"tilted frustum", BRepPrimAPI_MakeCone(gp_Ax2(gp_Pnt(1, 2, 3), gp_Dir(1, 1, 1)), 2, 1, 3).Shape()},
      {"torus sector", BRepPrimAPI_MakeTorus(2, 0.5, 2.0).Shape()},
      {"rounded box", rounded_box()},
      {"sphere cut by a box",
       BRepAlgoAPI_Common(sphere(), BRepPrimAPI_MakeBox(gp_Pnt(0.2, 0.3, 0.1), 5, 6, 6).Shape()).Shape()},
      {"sphere with a tilted hole",
       BRepAlgoAPI_Cut(sphere(), BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(-2, -2, -2), gp_Dir(1, 1, 1)), 0.5, 8).Shape())
           .Shape()}};
}

}  // namespace

TEST(Canonical, PrimitivesComeBackAsElementarySurfaces) {
  for (const auto& [name, shape] : primitives()) expect_round_trip(shape, name);
}

TEST(Canonical, BoxGivesSixPlanesAndCylinderOneCylinderTwoPlanes) {
  Recognised box, cylinder;
  const TopoDS_Shape b = nurbs(BRepPrimAPI_MakeBox(2, 3, 4).Shape());
  const TopoDS_Shape c = nurbs(BRepPrimAPI_MakeCylinder(1, 2).Shape());
  recognise_canonical_faces(b, 1e-6 * diagonal(b), box);
  recognise_canonical_faces(c, 1e-6 * diagonal(c), cylinder);
  expect_counts(box, Recognised{6, 0, 0, 0, 0}, "box");
  expect_counts(cylinder, Recognised{2, 1, 0, 0, 0}, "cylinder");
}

std::vector<std::pair<std::string, TopoDS_Shape>> builtins() {
  std::vector<std::pair<std::string, TopoDS_Shape>> out;
  for (const char* spec : {"builtin:block_hole", "builtin:disc", "builtin:plate_holes", "builtin:l_bracket"}) {
    out.emplace_back(spec, load_solid(spec).impl().shape);
  }
  return out;
}

TEST(Canonical, BuiltinModelsComeBack) {
  for (const auto& [name, shape] : builtins()) expect_round_trip(shape, name);
}

// As a user's file gives them: the B-spline copies written as BREP and read back. Their circles
// are then periodic rational quadratics with double knots (kinks in the parametrisation that
// OpenCASCADE's adaptor does not report for a periodic curve); the pcurves are fitted between
// the knots, and the holes and rims come back as cylinders.
TEST(Canonical, BuiltinModelsReadBackFromBRepFilesComeBack) {
  const std::filesystem::path path = mhx::test::temp_path("canonical_read_back.brep");
  for (const auto& [name, shape] : builtins()) {
    ASSERT_TRUE(BRepTools::Write(nurbs(shape), path.c_str())) << name;
    TopoDS_Shape read;
    BRep_Builder builder;
    ASSERT_TRUE(BRepTools::Read(read, path.c_str(), builder)) << name;
    expect_recognised(shape, read, name + " read back");
  }
  std::filesystem::remove(path);
}

TEST(Canonical, ToleranceFollowsTheModelSize) {
  auto models = primitives();
  for (auto& model : builtins()) models.push_back(std::move(model));
  for (const double factor : {1e-3, 1e3}) {
    for (const auto& [name, shape] : models) {
      expect_round_trip(scaled(shape, factor), name + " scaled by " + std::to_string(factor));
    }
  }
}

TEST(Canonical, PolynomialApproximationsComeBack) {
  // Rational surfaces approximated by polynomial B-splines to 1e-8 (as exporters that write no
  // rational B-splines do): within the tolerance of their surface, not on it.
  const Handle(ShapeCustom_RestrictionParameters) parameters = new ShapeCustom_RestrictionParameters;
  for (const auto& [name, shape] : primitives()) {
    const TopoDS_Shape polynomial = ShapeCustom::BSplineRestriction(nurbs(shape), 1e-8, 1e-8, 9, 50, GeomAbs_C1,
                                                                    GeomAbs_C1, true, true, parameters);
    expect_recognised(shape, polynomial, "polynomial " + name);
  }
}

TEST(Canonical, BezierPlanesComeBack) {
  // A planar Bezier patch (3 by 3 poles) extruded: its base and top are Bezier faces on planes.
  TColgp_Array2OfPnt poles(1, 3, 1, 3);
  for (int i = 1; i <= 3; ++i) {
    for (int j = 1; j <= 3; ++j) poles(i, j) = gp_Pnt((i - 1) * 0.5 + 0.1 * (j - 1), (j - 1) * 0.5, 0);
  }
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(new Geom_BezierSurface(poles), 1e-9);
  const TopoDS_Shape prism = BRepPrimAPI_MakePrism(face, gp_Vec(0.1, 0.2, 1)).Shape();
  Recognised counts;
  const TopoDS_Shape back = recognise_canonical_faces(prism, 1e-6 * diagonal(prism), counts);
  expect_counts(counts, Recognised{2, 0, 0, 0, 0}, "Bezier prism");
  EXPECT_TRUE(BRepCheck_Analyzer(back).IsValid());
  EXPECT_NEAR(volume(back) / volume(prism), 1, 1e-6);
}

TEST(Canonical, MovedSolidComesBack) {
  gp_Trsf t;
  t.SetRotation(gp_Ax1(gp_Pnt(1, 0, 0), gp_Dir(0, 1, 1)), 0.7);
  t.SetTranslationPart(gp_Vec(3, -2, 5));
  const TopoDS_Shape moved = box_with_hole().Moved(TopLoc_Location(t));
  expect_round_trip(moved, "box with a hole under a location");
}

TEST(Canonical, AnalyticSolidIsReturnedAsItIs) {
  const TopoDS_Shape s = box_with_hole();
  Recognised counts;
  EXPECT_TRUE(recognise_canonical_faces(s, 1e-6 * diagonal(s), counts).IsSame(s));
  EXPECT_EQ(counts.total(), 0);
}

TEST(Canonical, BulgedFaceStaysFreeForm) {
  // A square B-spline patch (4 by 4 poles, cubic) with one inner pole lifted by 1 % of its size,
  // extruded: the two bulged faces must stay B-splines, the four sides are planes.
  TColgp_Array2OfPnt poles(1, 4, 1, 4);
  for (int i = 1; i <= 4; ++i) {
    for (int j = 1; j <= 4; ++j) poles(i, j) = gp_Pnt((i - 1) / 3.0, (j - 1) / 3.0, 0);
  }
  poles(2, 3).SetZ(0.01);
  TColStd_Array1OfReal knots(1, 2);
  knots(1) = 0;
  knots(2) = 1;
  TColStd_Array1OfInteger mults(1, 2);
  mults.Init(4);
  const Handle(Geom_BSplineSurface) patch = new Geom_BSplineSurface(poles, knots, knots, mults, mults, 3, 3);
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(patch, 1e-9);
  const TopoDS_Shape solid = nurbs(BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, 0.5)).Shape());
  Recognised counts;
  const TopoDS_Shape back = recognise_canonical_faces(solid, 1e-6 * diagonal(solid), counts);
  expect_counts(counts, Recognised{4, 0, 0, 0, 0}, "bulged prism");
  EXPECT_EQ(kinds_of(back).total(), 4);
  EXPECT_TRUE(BRepCheck_Analyzer(back).IsValid());
  EXPECT_NEAR(volume(back) / volume(solid), 1, 1e-6);
}

TEST(Canonical, EllipticCylinderIsNoCylinder) {
  // One axis stretched by 1 %: the side is within 1e-2 of a cylinder but not within the tolerance.
  gp_GTrsf stretch;
  stretch.SetValue(1, 1, 1.01);
  const TopoDS_Shape solid = BRepBuilderAPI_GTransform(BRepPrimAPI_MakeCylinder(1, 2).Shape(), stretch, true).Shape();
  Recognised counts;
  const TopoDS_Shape back = recognise_canonical_faces(nurbs(solid), 1e-6 * diagonal(solid), counts);
  expect_counts(counts, Recognised{2, 0, 0, 0, 0}, "elliptic cylinder");
  EXPECT_TRUE(BRepCheck_Analyzer(back).IsValid());
}
