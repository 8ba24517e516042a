// Built-in parametric solids, built with OpenCASCADE primitives and booleans.
#include "geometry/builtin_models.h"

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeSolid.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepFill.hxx>
#include <BRepLib.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <ShapeUpgrade_UnifySameDomain.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <gp_Ax2.hxx>
#include <cmath>

#include "core/error.h"
#include "geometry/occ_solid.h"

namespace mhx::geometry {
namespace {

using Values = std::map<std::string, double>;

TopoDS_Shape first_solid(const TopoDS_Shape& s) {
  TopExp_Explorer ex(s, TopAbs_SOLID);
  if (!ex.More()) throw InputError("built-in model construction produced no solid");
  return ex.Current();
}

/// Merges coplanar faces left by booleans so that each geometric face is one face.
TopoDS_Shape clean(const TopoDS_Shape& s) {
  ShapeUpgrade_UnifySameDomain unify(s, true, true, false);
  unify.Build();
  return first_solid(unify.Shape());
}

TopoDS_Shape box(double x0, double y0, double z0, double lx, double ly, double lz) {
  return BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, z0), lx, ly, lz).Shape();
}

TopoDS_Shape cylinder_z(double cx, double cy, double z0, double r, double h) {
  return BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(cx, cy, z0), gp::DZ()), r, h).Shape();
}

TopoDS_Shape extrude_polygon(const std::vector<gp_Pnt>& pts, double height) {
  BRepBuilderAPI_MakePolygon poly;
  for (const auto& p : pts) poly.Add(p);
  poly.Close();
  TopoDS_Face face = BRepBuilderAPI_MakeFace(poly.Wire(), true).Face();
  return BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, height)).Shape();
}

TopoDS_Shape ngon_prism(int n, double radius, double length) {
  if (n < 3 || n > 64) throw InputError("builtin prism: n must be between 3 and 64");
  std::vector<gp_Pnt> pts;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n + M_PI / 2;
    pts.emplace_back(radius * std::cos(a), radius * std::sin(a), 0);
  }
  return extrude_polygon(pts, length);
}

TopoDS_Shape half_disc(double radius, double thickness) {
  TopoDS_Shape disc = cylinder_z(0, 0, 0, radius, thickness);
  TopoDS_Shape cutter = box(-2 * radius, -2 * radius, -1, 4 * radius, 2 * radius, thickness + 2);
  return clean(BRepAlgoAPI_Cut(disc, cutter).Shape());
}

TopoDS_Shape plate_holes(double radius, double thickness, int holes, double hole_r) {
  if (holes < 0 || holes > 2) throw InputError("builtin plate_holes: holes must be 0, 1 or 2");
  if (hole_r <= 0 || hole_r * 2.2 >= radius) throw InputError("builtin plate_holes: hole_radius too large for radius");
  TopoDS_Shape s = cylinder_z(0, 0, 0, radius, thickness);
  const double off = holes == 2 ? 0.45 * radius : 0.0;
  for (int i = 0; i < holes; ++i) {
    const double cx = holes == 2 ? (i == 0 ? -off : off) : 0.0;
    s = BRepAlgoAPI_Cut(s, cylinder_z(cx, 0, -1, hole_r, thickness + 2)).Shape();
  }
  return clean(s);
}

TopoDS_Shape block_hole(double lx, double ly, double lz, double hole_r) {
  if (2 * hole_r >= std::min(lx, ly)) throw InputError("builtin block_hole: hole_radius too large");
  TopoDS_Shape b = box(-lx / 2, -ly / 2, 0, lx, ly, lz);
  return clean(BRepAlgoAPI_Cut(b, cylinder_z(0, 0, -1, hole_r, lz + 2)).Shape());
}

TopoDS_Shape l_bracket(double a, double b, double t, double w) {
  if (t >= a || t >= b) throw InputError("builtin l_bracket: thickness must be below both leg lengths");
  std::vector<gp_Pnt> pts = {{0, 0, 0}, {a, 0, 0}, {a, t, 0}, {t, t, 0}, {t, b, 0}, {0, b, 0}};
  return extrude_polygon(pts, w);
}

TopoDS_Shape plate_boss(double lx, double ly, double t, double bx, double by, double bh) {
  if (bx >= lx || by >= ly) throw InputError("builtin plate_boss: boss larger than the plate");
  TopoDS_Shape plate = box(-lx / 2, -ly / 2, 0, lx, ly, t);
  TopoDS_Shape boss = box(-bx / 2, -by / 2, t, bx, by, bh);
  return clean(BRepAlgoAPI_Fuse(plate, boss).Shape());
}

/// A round plate with a rectangular boss on top, centred. The plate's mid-surface is a disc
/// with a rectangular hole; its cross field has four negative singularities around the boss.
TopoDS_Shape disc_boss(double r, double t, double bx, double by, double bh) {
  if (bx * bx + by * by >= 4 * r * r) throw InputError("builtin disc_boss: boss larger than the plate");
  TopoDS_Shape plate = cylinder_z(0, 0, 0, r, t);
  TopoDS_Shape boss = box(-bx / 2, -by / 2, t, bx, by, bh);
  return clean(BRepAlgoAPI_Fuse(plate, boss).Shape());
}

/// A rectangular plate with a cylindrical boss on top, centred (paper Figs. 30–34 in small):
/// the plate's mid-surface has a hole under the boss, bounded by the concave circle, and its
/// cross field turns from the plate's sides to that circle through four positive singularities.
TopoDS_Shape plate_cyl_boss(double lx, double ly, double t, double br, double bh) {
  if (2 * br >= std::min(lx, ly)) throw InputError("builtin plate_cyl_boss: boss larger than the plate");
  TopoDS_Shape plate = box(-lx / 2, -ly / 2, 0, lx, ly, t);
  return clean(BRepAlgoAPI_Fuse(plate, cylinder_z(0, 0, t, br, bh)).Shape());
}

/// Paper Fig. 7: an elongated triangular prism (along z) whose section changes along its length.
/// The corner at A keeps angle `a`; the corner at B opens from `b0` to `b1`, so the side face
/// through B twists (a ruled face) and the angle between the touching vectors of the bottom and
/// that face, 180° − b, passes 135° where b passes 45°.
TopoDS_Shape flip_prism(double width, double length, double a_deg, double b0_deg, double b1_deg) {
  const double a = a_deg * M_PI / 180;
  auto apex = [&](double b_deg, double z) {
    const double b = b_deg * M_PI / 180;
    if (a + b >= M_PI - 1e-6) throw InputError("builtin flip_prism: corner angles a + b must stay below 180");
    const double s = width * std::sin(b) / std::sin(a + b);  // |AC|, law of sines
    return gp_Pnt(s * std::cos(a), s * std::sin(a), z);
  };
  const gp_Pnt A0(0, 0, 0), B0(width, 0, 0), C0 = apex(b0_deg, 0);
  const gp_Pnt A1(0, 0, length), B1(width, 0, length), C1 = apex(b1_deg, length);
  auto planar = [](std::initializer_list<gp_Pnt> pts) {
    BRepBuilderAPI_MakePolygon poly;
    for (const auto& p : pts) poly.Add(p);
    poly.Close();
    return BRepBuilderAPI_MakeFace(poly.Wire(), true).Face();
  };
  BRepBuilderAPI_Sewing sew(1e-7);
  sew.Add(planar({A0, B0, B1, A1}));  // bottom, y = 0
  sew.Add(planar({A0, C0, C1, A1}));  // the side through A: planar (C stays on A's ray)
  sew.Add(planar({A0, B0, C0}));      // end caps
  sew.Add(planar({A1, B1, C1}));
  sew.Add(BRepFill::Face(BRepBuilderAPI_MakeEdge(B0, C0).Edge(), BRepBuilderAPI_MakeEdge(B1, C1).Edge()));
  sew.Perform();
  TopExp_Explorer ex(sew.SewedShape(), TopAbs_SHELL);
  if (!ex.More()) throw InputError("builtin flip_prism: the faces did not sew into a shell");
  BRepBuilderAPI_MakeSolid solid(TopoDS::Shell(ex.Current()));
  TopoDS_Solid out = solid.Solid();
  BRepLib::OrientClosedSolid(out);
  return out;
}

double get(const Values& v, const char* key) { return v.at(key); }

}  // namespace

const std::vector<BuiltinModel>& builtin_models() {
  static const std::vector<BuiltinModel> models = {
      {"box", "rectangular box", {{"lx", 6, "length along x"}, {"ly", 4, "length along y"}, {"lz", 2, "length along z"}}},
      {"long_prism", "long regular n-gon prism (axis along z)",
       {{"n", 3, "number of sides"}, {"radius", 1, "circumradius of the section"}, {"length", 6, "length along z"}}},
      {"short_prism", "short regular n-gon prism: an n-gon plate",
       {{"n", 3, "number of sides"}, {"radius", 2, "circumradius of the section"}, {"length", 0.4, "thickness along z"}}},
      {"plate_holes", "thin circular plate with through holes",
       {{"radius", 5, "plate radius"}, {"thickness", 0.6, "plate thickness"}, {"holes", 2, "number of holes (0-2)"},
        {"hole_radius", 1, "hole radius"}}},
      {"half_disc", "thin half-disc plate", {{"radius", 5, "disc radius"}, {"thickness", 0.5, "plate thickness"}}},
      {"disc", "thin disc", {{"radius", 5, "disc radius"}, {"thickness", 0.5, "disc thickness"}}},
      {"block_hole", "block with a cylindrical through hole (along z)",
       {{"lx", 6, "length along x"}, {"ly", 4, "length along y"}, {"lz", 3, "length along z"},
        {"hole_radius", 1, "hole radius"}}},
      {"l_bracket", "L-shaped bracket (an L profile extruded along z)",
       {{"a", 4, "leg length along x"}, {"b", 4, "leg length along y"}, {"thickness", 1, "leg thickness"},
        {"width", 3, "extrusion length along z"}}},
      {"plate_boss", "plate with a rectangular boss on top",
       {{"lx", 10, "plate length along x"}, {"ly", 8, "plate length along y"}, {"thickness", 1, "plate thickness"},
        {"bx", 4, "boss length along x"}, {"by", 3, "boss length along y"}, {"bh", 1, "boss height"}}},
      {"disc_boss", "round plate with a rectangular boss on top",
       {{"radius", 5, "plate radius"}, {"thickness", 1, "plate thickness"}, {"bx", 4, "boss length along x"},
        {"by", 3, "boss length along y"}, {"bh", 1, "boss height"}}},
      {"plate_cyl_boss", "rectangular plate with a cylindrical boss on top",
       {{"lx", 10, "plate length along x"}, {"ly", 10, "plate length along y"}, {"thickness", 1, "plate thickness"},
        {"boss_radius", 2, "boss radius"}, {"bh", 1, "boss height"}}},
      {"flip_prism", "elongated triangular prism whose section changes along z (paper Fig. 7)",
       {{"width", 2, "bottom side of the section (along x)"}, {"length", 6, "length along z"},
        {"a", 40, "section angle at the first bottom corner (degrees)"},
        {"b0", 40, "section angle at the second bottom corner at z = 0 (degrees)"},
        {"b1", 50, "that angle at z = length (degrees)"}}},
  };
  return models;
}

TopoDS_Shape make_builtin(const std::string& name, const std::map<std::string, double>& overrides) {
  const BuiltinModel* model = nullptr;
  for (const auto& m : builtin_models())
    if (m.name == name) model = &m;
  if (!model) throw InputError("unknown built-in model '" + name + "' (see 'medialhex models')");
  Values v;
  for (const auto& p : model->params) v[p.key] = p.default_value;
  for (const auto& [key, value] : overrides) {
    if (!v.count(key)) throw InputError("built-in model '" + name + "' has no parameter '" + key + "'");
    if (!(value > 0) && !(key == "holes" && value == 0))
      throw InputError("built-in model '" + name + "': parameter '" + key + "' must be positive");
    v[key] = value;
  }
  if (name == "box") return box(-get(v, "lx") / 2, -get(v, "ly") / 2, -get(v, "lz") / 2, get(v, "lx"), get(v, "ly"), get(v, "lz"));
  if (name == "long_prism" || name == "short_prism")
    return ngon_prism(static_cast<int>(std::lround(get(v, "n"))), get(v, "radius"), get(v, "length"));
  if (name == "plate_holes")
    return plate_holes(get(v, "radius"), get(v, "thickness"), static_cast<int>(std::lround(get(v, "holes"))),
                       get(v, "hole_radius"));
  if (name == "half_disc") return half_disc(get(v, "radius"), get(v, "thickness"));
  if (name == "disc") return cylinder_z(0, 0, 0, get(v, "radius"), get(v, "thickness"));
  if (name == "block_hole") return block_hole(get(v, "lx"), get(v, "ly"), get(v, "lz"), get(v, "hole_radius"));
  if (name == "l_bracket") return l_bracket(get(v, "a"), get(v, "b"), get(v, "thickness"), get(v, "width"));
  if (name == "plate_boss")
    return plate_boss(get(v, "lx"), get(v, "ly"), get(v, "thickness"), get(v, "bx"), get(v, "by"), get(v, "bh"));
  if (name == "disc_boss")
    return disc_boss(get(v, "radius"), get(v, "thickness"), get(v, "bx"), get(v, "by"), get(v, "bh"));
  if (name == "plate_cyl_boss")
    return plate_cyl_boss(get(v, "lx"), get(v, "ly"), get(v, "thickness"), get(v, "boss_radius"), get(v, "bh"));
  if (name == "flip_prism")
    return flip_prism(get(v, "width"), get(v, "length"), get(v, "a"), get(v, "b0"), get(v, "b1"));
  throw InputError("built-in model '" + name + "' is listed but not implemented");
}

}  // namespace mhx::geometry
