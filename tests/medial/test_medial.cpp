// Stage 2: the medial object. Analytic topology (box, prisms, plates) and invariants on every
// built-in and HexMe model: radius = exact distance to the boundary, touching vectors of
// length radius ending on the entity they name, planar bisectors planar, determinism.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <set>

#include "core/error.h"
#include "geometry/geometry.h"
#include "medial/point_grid.h"
#include "medial/validate.h"
#include "test_support.h"

using namespace mhx;
using namespace mhx::medial;
using mhx::test::medial_run;

namespace {

/// The boundary faces a medial edge or vertex touches (via its generators).
std::set<int> faces_of(const MedialObject& mo, const std::vector<int>& generators) {
  std::set<int> faces;
  for (int g : generators)
    if (mo.generators[g].kind == EntityKind::Face) faces.insert(mo.generators[g].members[0]);
  return faces;
}

bool is_planar_model(const geometry::BoundaryModel& b) {
  for (const auto& f : b.faces)
    if (f.type != geometry::SurfaceType::Plane) return false;
  return true;
}

/// Largest distance of a sheet's points from their least-squares plane.
double plane_fit_residual(const MedialObject& mo, const MedialSurface& s) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int p : s.points) c += mo.points[p].position;
  c /= static_cast<double>(s.points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int p : s.points) {
    const Eigen::Vector3d d = mo.points[p].position - c;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d n = eig.eigenvectors().col(0);
  double worst = 0;
  for (int p : s.points) worst = std::max(worst, std::abs((mo.points[p].position - c).dot(n)));
  return worst;
}

void check_invariants(const std::string& input) {
  SCOPED_TRACE(input);
  const auto& run = medial_run(input);
  const auto& mo = run.medial;
  const auto& b = run.boundary;
  ASSERT_GT(mo.surfaces.size(), 0u);
  const double tol = is_planar_model(b) ? 1e-3 : 5e-3;
  geometry::ExactGeometry exact(run.solid, b);
  // Every point against exact projections on every boundary entity (run_medial checks them all).
  EXPECT_LE(run.report["medial"]["max_radius_error"].get<double>(), tol);
  EXPECT_EQ(run.report["medial"]["checked_points"].get<int>(), static_cast<int>(mo.points.size()));
  // Footprint vertices whose ball was not found leave notches in their sheets: few of them
  // (a ratchet: 2.9 % on s10o at worst, 0.05 % on the round boss since closed edges have no
  // ends; it was a notch there that bent a partition surface).
  EXPECT_GT(mo.lifted_points, 0);
  EXPECT_LE(mo.failed_lifts, 0.03 * mo.lifted_points);
  EXPECT_EQ(run.report["medial"]["failed_lifts"].get<int>(), mo.failed_lifts);
  // Touching vectors end on the entity they name (a subsample: BRepExtrema per entity is slow).
  const int stride = std::max<int>(1, static_cast<int>(mo.points.size()) / 400);
  const MedialCheck c = check_medial(mo, exact, b.diagonal, stride, true, /*brep_extrema=*/true);
  std::cout << input << ": radius error (BRepExtrema subsample) " << c.max_radius_error << ", touch end error "
            << c.max_touch_entity_error << "\n";
  EXPECT_LE(c.max_touch_length_error, tol);
  EXPECT_LE(c.max_touch_entity_error, tol);
  EXPECT_LE(c.max_radius_error, tol);
  // Radius 0 only where a sheet ends on a convex edge: on the boundary, touching two faces.
  for (const auto& p : mo.points) {
    EXPECT_GE(p.touches.size(), 2u);
    EXPECT_GE(p.radius, 0);
    if (p.radius == 0) {
      EXPECT_LT(exact.distance_to_boundary_fast(p.position), 1e-9 * b.diagonal);
      for (const auto& t : p.touches) EXPECT_EQ(t.vector.norm(), 0.0);
    }
  }
  // Sheets between two planar faces lie in their bisector plane.
  for (size_t s = 0; s < mo.surfaces.size(); ++s) {
    const auto& surf = mo.surfaces[s];
    const auto& ga = mo.generators[surf.generators[0]];
    const auto& gb = mo.generators[surf.generators[1]];
    const bool planar = ga.kind == EntityKind::Face && gb.kind == EntityKind::Face &&
                        b.faces[ga.members[0]].type == geometry::SurfaceType::Plane &&
                        b.faces[gb.members[0]].type == geometry::SurfaceType::Plane;
    if (planar) {
      EXPECT_LE(plane_fit_residual(mo, surf) / b.diagonal, 1e-3) << "surface " << s;
    }
    // Every point of a sheet touches both of the sheet's generators: it names the generator,
    // or (where sheets meet tangentially, at a concave or smooth edge, and two contacts
    // merged) one of its touching points lies on the closure of the generator.
    for (int p : surf.points) {
      for (const auto* g : {&ga, &gb}) {
        const EntityRef e{g->kind, g->members[0]};
        bool touched = false;
        for (const auto& t : mo.points[p].touches) touched = touched || t.entity == e;
        for (const auto& t : mo.points[p].touches)
          touched = touched || exact.distance_to_entity(e, mo.points[p].position + t.vector) < 1e-6 * b.diagonal;
        EXPECT_TRUE(touched) << "surface " << s << " point " << p << " does not touch generator " << e.index;
      }
    }
  }
}

}  // namespace

TEST(MedialTopology, BoxHas13Surfaces12Edges4Vertices) {
  const auto& mo = medial_run("builtin:box:lx=6,ly=4,lz=2").medial;
  EXPECT_EQ(mo.surfaces.size(), 13u);
  EXPECT_EQ(mo.edges.size(), 12u);
  ASSERT_EQ(mo.vertices.size(), 4u);
  for (const auto& v : mo.vertices) {
    EXPECT_EQ(faces_of(mo, v.generators).size(), 4u);
    EXPECT_NEAR(mo.points[v.point].radius, 1.0, 1e-9);
    // At (±2, ±1, 0): touching top, bottom and the two nearest sides.
    const auto& p = mo.points[v.point].position;
    EXPECT_NEAR(std::abs(p.x()), 2.0, 1e-9);
    EXPECT_NEAR(std::abs(p.y()), 1.0, 1e-9);
    EXPECT_NEAR(p.z(), 0.0, 1e-9);
  }
  for (const auto& e : mo.edges) EXPECT_EQ(e.generators.size(), 3u);
}

TEST(MedialTopology, LongTriangularPrismHasAnAxialEdgeTouchingThreeSides) {
  const auto& run = medial_run("builtin:long_prism:n=3,radius=1,length=6");
  const auto& mo = run.medial;
  EXPECT_EQ(mo.surfaces.size(), 9u);
  EXPECT_EQ(mo.edges.size(), 7u);
  EXPECT_EQ(mo.vertices.size(), 2u);
  int axial = 0;
  for (const auto& e : mo.edges) {
    bool on_axis = true;
    for (int p : e.polyline) {
      const auto& x = mo.points[p].position;
      on_axis = on_axis && std::hypot(x.x(), x.y()) < 1e-6;
    }
    if (!on_axis) continue;
    ++axial;
    const auto faces = faces_of(mo, e.generators);
    EXPECT_EQ(faces.size(), 3u);
    for (int f : faces) EXPECT_LT(std::abs(run.boundary.faces[f].plane_normal.z()), 1e-9) << "a side face";
    // Inradius of a triangle with circumradius 1 is 1/2.
    for (int p : e.polyline) EXPECT_NEAR(mo.points[p].radius, 0.5, 1e-9);
    EXPECT_GT(e.length, 6 - 2 * 0.5 - 1e-6);
  }
  EXPECT_EQ(axial, 1);
}

TEST(MedialTopology, ThinPlateHasOneMidSurfaceBetweenItsLargeFaces) {
  const auto& run = medial_run("builtin:box:lx=10,ly=8,lz=0.5");
  const auto& mo = run.medial;
  int mid = 0;
  for (const auto& s : mo.surfaces) {
    const auto& fa = run.boundary.faces[mo.generators[s.generators[0]].members[0]];
    const auto& fb = run.boundary.faces[mo.generators[s.generators[1]].members[0]];
    if (std::abs(fa.plane_normal.z()) > 0.99 && std::abs(fb.plane_normal.z()) > 0.99) {
      ++mid;
      for (int p : s.points) EXPECT_NEAR(mo.points[p].position.z(), 0.0, 1e-9);
      // The mid-surface spans the plate but for a band of width = half thickness at the rim.
      EXPECT_NEAR(s.area, (10 - 0.5) * (8 - 0.5), 0.1 * 9.5 * 7.5);
    }
  }
  EXPECT_EQ(mid, 1);
  EXPECT_EQ(mo.surfaces.size(), 13u);
}

TEST(MedialTopology, DiscAndPlateWithHoles) {
  const auto& disc = medial_run("builtin:disc").medial;
  EXPECT_EQ(disc.surfaces.size(), 3u);
  EXPECT_EQ(disc.edges.size(), 1u);
  EXPECT_EQ(disc.vertices.size(), 0u);
  const auto& holes = medial_run("builtin:plate_holes").medial;
  EXPECT_EQ(holes.surfaces.size(), 7u);  // mid-surface, 2 at the rim, 2 per hole
  EXPECT_EQ(holes.edges.size(), 3u);     // the rim circle and one circle per hole
}

TEST(MedialTopology, PentagonalPrismAxisIsOneEdgeTouchingFiveFaces) {
  const auto& mo = medial_run("builtin:long_prism:n=5").medial;
  int five = 0;
  for (const auto& e : mo.edges) five += faces_of(mo, e.generators).size() == 5;
  EXPECT_EQ(five, 1);
  EXPECT_EQ(mo.vertices.size(), 2u);
  for (const auto& v : mo.vertices) EXPECT_EQ(faces_of(mo, v.generators).size(), 6u);
}

/// Smallest angle of a triangle, degrees.
double min_angle_deg(const Vec3& a, const Vec3& b, const Vec3& c) {
  auto ang = [](const Vec3& p, const Vec3& q, const Vec3& r) {
    return std::acos(std::clamp((q - p).normalized().dot((r - p).normalized()), -1.0, 1.0)) * 180 / M_PI;
  };
  return std::min({ang(a, b, c), ang(b, c, a), ang(c, a, b)});
}

TEST(MedialMesh, RemeshedSheetsAreCleanOrientedManifolds) {
  for (const std::string spec : {"builtin:box", "builtin:block_hole", "builtin:l_bracket", "builtin:plate_holes"}) {
    SCOPED_TRACE(spec);
    const auto& mo = medial_run(spec).medial;
    int remeshed = 0, slivers = 0, total = 0;
    for (const auto& s : mo.surfaces) {
      if (!s.remeshed) continue;
      ++remeshed;
      std::map<std::pair<int, int>, int> directed;
      for (const auto& t : s.triangles) {
        const Vec3 &a = mo.points[s.points[t[0]]].position, &b = mo.points[s.points[t[1]]].position,
                   &c = mo.points[s.points[t[2]]].position;
        EXPECT_GT((b - a).cross(c - a).norm(), 0);
        ++total;
        slivers += min_angle_deg(a, b, c) < 10;
        for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
      }
      // Manifold and consistently oriented: no directed edge twice; an interior edge appears
      // once in each direction.
      for (const auto& [e, n] : directed) EXPECT_EQ(n, 1);
    }
    EXPECT_GT(remeshed, 0);
    std::cout << spec << ": " << remeshed << " re-meshed sheets, " << slivers << " of " << total
              << " triangles under 10 degrees\n";
    EXPECT_LT(slivers, 0.03 * total);
  }
}

TEST(MedialMesh, BoxSheetsAreExactRegions) {
  const auto& run = medial_run("builtin:box:lx=6,ly=4,lz=2");
  const auto& mo = run.medial;
  int with_zero_radius = 0;
  for (const auto& s : mo.surfaces) {
    ASSERT_TRUE(s.remeshed);
    const auto& fa = run.boundary.faces[mo.generators[s.generators[0]].members[0]];
    const auto& fb = run.boundary.faces[mo.generators[s.generators[1]].members[0]];
    if (std::abs(fa.plane_normal.z()) > 0.99 && std::abs(fb.plane_normal.z()) > 0.99) {
      EXPECT_NEAR(s.area, 4.0 * 2.0, 1e-9);  // |x| <= 2, |y| <= 1 at z = 0
      continue;
    }
    // Every other sheet ends on the convex edge between its two faces, with radius 0.
    bool zero = false;
    for (int p : s.points) zero = zero || mo.points[p].radius == 0;
    with_zero_radius += zero;
  }
  EXPECT_EQ(with_zero_radius, 12);
}

TEST(MedialTopology, LBracketHas23Sheets) {
  // Cross-section: 9 medial-axis branches (corner bisector, 2 parabolic arcs around the
  // concave edge, 2 leg mid-lines, 4 end branches), extruded; plus, at each of the two end
  // caps, one sheet with each of the 6 long faces and one with the concave edge.
  const auto& run = medial_run("builtin:l_bracket");
  const auto& mo = run.medial;
  EXPECT_EQ(mo.surfaces.size(), 23u);
  int with_edge = 0;
  for (const auto& s : mo.surfaces)
    for (int g : s.generators) with_edge += mo.generators[g].kind == EntityKind::Edge;
  EXPECT_EQ(with_edge, 4);  // 2 parabolic sheets and 2 cap sheets touch the concave edge
}

TEST(MedialTopology, PlateWithBossHas30Sheets) {
  // Plate: mid-sheet, 8 edge sheets and 4 corner sheets; boss: mid-sheet (boss top to plate
  // bottom), 4 top-edge and 4 corner sheets; per concave edge a sheet to the plate bottom,
  // and a sheet between each pair of concave edges meeting at a boss corner.
  const auto& mo = medial_run("builtin:plate_boss").medial;
  EXPECT_EQ(mo.surfaces.size(), 30u);
  int edge_face = 0, edge_edge = 0;
  for (const auto& s : mo.surfaces) {
    const int n = (mo.generators[s.generators[0]].kind == EntityKind::Edge) +
                  (mo.generators[s.generators[1]].kind == EntityKind::Edge);
    edge_face += n == 1;
    edge_edge += n == 2;
  }
  EXPECT_EQ(edge_face, 4);
  EXPECT_EQ(edge_edge, 4);
}

TEST(MedialTopology, CubeCentreIsOneVertexTouchingSixFaces) {
  const auto& mo = medial_run(test::model_path("hexme/s01o_cube.step")).medial;
  ASSERT_EQ(mo.vertices.size(), 1u);
  EXPECT_EQ(faces_of(mo, mo.vertices[0].generators).size(), 6u);
  EXPECT_EQ(mo.surfaces.size(), 12u);
  EXPECT_EQ(mo.edges.size(), 8u);
}

class BuiltinInvariants : public ::testing::TestWithParam<std::string> {};
TEST_P(BuiltinInvariants, RadiusTouchingVectorsPlanarity) { check_invariants(GetParam()); }
INSTANTIATE_TEST_SUITE_P(Medial, BuiltinInvariants, ::testing::ValuesIn(test::builtin_specs()));

class HexMeInvariants : public ::testing::TestWithParam<std::string> {};
TEST_P(HexMeInvariants, RadiusTouchingVectorsPlanarity) { check_invariants(test::model_path("hexme/" + GetParam())); }
INSTANTIATE_TEST_SUITE_P(Medial, HexMeInvariants, ::testing::ValuesIn(test::hexme_generic()));

class HexMeDegenerate : public ::testing::TestWithParam<std::string> {};
TEST_P(HexMeDegenerate, IsReportedAsDegenerate) {
  try {
    app::run_medial(test::model_path("hexme/" + GetParam()), {}, {});
    FAIL() << "no error";
  } catch (const StageError& e) {
    EXPECT_EQ(e.stage, "medial");
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos) << e.what();
  }
}
INSTANTIATE_TEST_SUITE_P(Medial, HexMeDegenerate, ::testing::ValuesIn(test::hexme_degenerate()));

TEST(Medial, IsDeterministic) {
  for (const std::string spec : {"builtin:l_bracket", "builtin:half_disc"}) {
    const auto a = app::run_medial(spec, {}, {});
    const auto b = app::run_medial(spec, {}, {});
    ASSERT_EQ(a.medial.points.size(), b.medial.points.size()) << spec;
    for (size_t i = 0; i < a.medial.points.size(); ++i)
      ASSERT_EQ(a.medial.points[i].position, b.medial.points[i].position) << spec;
    ASSERT_EQ(a.medial.surfaces.size(), b.medial.surfaces.size());
    for (size_t s = 0; s < a.medial.surfaces.size(); ++s)
      EXPECT_EQ(a.medial.surfaces[s].triangles, b.medial.surfaces[s].triangles);
  }
}

namespace {

/// The largest distance, in sample spacings, from a border vertex of a re-meshed sheet to
/// whatever should be there: the solid's boundary (radius 0), a medial edge, or another sheet
/// (a seam the stage kept no edge for); distances to segments (edge pieces and other sheets'
/// mesh edges), capped at 3 spacings. A hole in a sheet, or a border that stops short of a
/// convex edge, shows as a large value.
double worst_border_gap(const MedialObject& mo, int* surface) {
  const double h = mo.spacing;
  struct Segment {
    Vec3 a, b;
    int surface;  ///< -1 for a medial edge
  };
  std::vector<Segment> segments;
  for (const auto& e : mo.edges)
    for (size_t k = 0; k + 1 < e.polyline.size(); ++k)
      segments.push_back({mo.points[e.polyline[k]].position, mo.points[e.polyline[k + 1]].position, -1});
  for (size_t s = 0; s < mo.surfaces.size(); ++s)
    for (const auto& t : mo.surfaces[s].triangles)
      for (int k = 0; k < 3; ++k)
        segments.push_back({mo.points[mo.surfaces[s].points[t[k]]].position,
                            mo.points[mo.surfaces[s].points[t[(k + 1) % 3]]].position, static_cast<int>(s)});
  // Segments by the grid cell (size 4h) of their midpoint; a segment of length ≤ 2h within
  // 3h of a point has its midpoint within 4h, so the 27 cells around the point hold it.
  auto cell = [&](const Vec3& x) {
    return std::array<long, 3>{std::lround(std::floor(x.x() / (4 * h))), std::lround(std::floor(x.y() / (4 * h))),
                               std::lround(std::floor(x.z() / (4 * h)))};
  };
  std::map<std::array<long, 3>, std::vector<int>> grid;
  std::vector<int> long_segments;
  for (size_t i = 0; i < segments.size(); ++i) {
    if ((segments[i].b - segments[i].a).norm() > 2 * h) long_segments.push_back(static_cast<int>(i));
    else grid[cell(0.5 * (segments[i].a + segments[i].b))].push_back(static_cast<int>(i));
  }
  auto seg_dist = [](const Segment& sg, const Vec3& p) {
    const Vec3 ab = sg.b - sg.a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - sg.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (sg.a + t * ab - p).norm();
  };
  double worst = 0;
  for (size_t s = 0; s < mo.surfaces.size(); ++s) {
    const auto& surf = mo.surfaces[s];
    if (!surf.remeshed) continue;
    std::map<std::pair<int, int>, int> uses;
    for (const auto& t : surf.triangles)
      for (int k = 0; k < 3; ++k) ++uses[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
    std::set<int> border;
    for (const auto& [e, n] : uses)
      if (n == 1) border.insert(e.first), border.insert(e.second);
    for (int v : border) {
      const MedialPoint& p = mo.points[surf.points[v]];
      double d = std::min(3 * h, p.radius);  // radius 0 on a convex edge
      const auto c = cell(p.position);
      auto consider = [&](int i) {
        if (segments[i].surface != static_cast<int>(s)) d = std::min(d, seg_dist(segments[i], p.position));
      };
      for (long dx = -1; dx <= 1; ++dx)
        for (long dy = -1; dy <= 1; ++dy)
          for (long dz = -1; dz <= 1; ++dz)
            if (auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz}); it != grid.end())
              for (int i : it->second) consider(i);
      for (int i : long_segments) consider(i);
      if (d / h > worst) worst = d / h, *surface = static_cast<int>(s);
    }
  }
  return worst;
}

}  // namespace

// Re-meshed sheets have no holes and no ragged borders: every border vertex is on the
// boundary, on a medial edge or next to another sheet, within 1.5 spacings (a sheet's own
// points and a seam's are up to about one spacing apart). Growth that lost a cylinder left
// holes over 3 spacings wide on i10o, and rim vertices labelled by a far face left saw-tooth
// borders along convex edges. On the plate with a boss, the boss's corner sheets end at the
// boss's foot next to Voronoi-fan sheets of its concave edges, which stop 2.4 spacings short.
void expect_sheet_borders_meet(const std::string& input, double allowed) {
  const auto& run = medial_run(input);
  int surface = -1;
  const double gap = worst_border_gap(run.medial, &surface);
  std::cout << input << ": worst border gap " << gap << " spacings (surface " << surface << ")\n";
  EXPECT_LE(gap, allowed) << "surface " << surface;
}
TEST_P(HexMeInvariants, RemeshedSheetBordersMeetSomething) {
  expect_sheet_borders_meet(test::model_path("hexme/" + GetParam()), 1.5);
}
TEST_P(BuiltinInvariants, RemeshedSheetBordersMeetSomething) {
  // The rectangular bosses' corner sheets end next to the Voronoi fans of their concave edges.
  const bool boss = GetParam() == "builtin:plate_boss" || GetParam() == "builtin:disc_boss";
  expect_sheet_borders_meet(GetParam(), boss ? 2.5 : 1.5);
}

// Between a generator and one in its closure (a concave edge and the corner at its end, a
// face and its concave edge) there is no sheet: where the nearest point passes from one to the
// other, the ball touches both at one foot. s10o had three such (its wedge's concave edge z = 5
// and the corner at the sphere's centre, the wedge face and its two concave edges): strips in
// the planes where the sheets of other generators change their nearest entity smoothly, which
// sent streamlines across the solid. A sheet between such generators would have to touch them
// at two feet at most of its points.
void expect_no_sheet_within_a_closure(const std::string& input) {
  const auto& run = medial_run(input);
  const auto& mo = run.medial;
  const auto& b = run.boundary;
  auto in_closure = [&](const Generator& lo, const Generator& hi) {  // lo of lower dimension
    if (lo.kind == EntityKind::Vertex && hi.kind == EntityKind::Edge) {
      const auto& v = b.edges[hi.members[0]].vertices;
      return v[0].value == lo.members[0] || v[1].value == lo.members[0];
    }
    for (int f : hi.members) {
      if (hi.kind != EntityKind::Face) break;
      const auto& face = b.faces[f];
      if (lo.kind == EntityKind::Edge && std::count(face.edges.begin(), face.edges.end(), EdgeId(lo.members[0]))) return true;
      if (lo.kind == EntityKind::Vertex && std::count(face.vertices.begin(), face.vertices.end(), VertexId(lo.members[0])))
        return true;
    }
    return false;
  };
  int within = 0;
  for (size_t s = 0; s < mo.surfaces.size(); ++s) {
    const auto& sh = mo.surfaces[s];
    const Generator &g0 = mo.generators[sh.generators[0]], &g1 = mo.generators[sh.generators[1]];
    const bool first_lower = static_cast<int>(g0.kind) > static_cast<int>(g1.kind);
    if (!in_closure(first_lower ? g0 : g1, first_lower ? g1 : g0)) continue;
    ++within;
    // Its points touch both, at feet apart.
    auto touches = [&](const MedialPoint& p, const Generator& g) {
      return std::any_of(p.touches.begin(), p.touches.end(), [&](const Touch& t) {
        return t.entity.kind == g.kind && std::count(g.members.begin(), g.members.end(), t.entity.index);
      });
    };
    int both = 0;
    for (int p : sh.points) both += touches(mo.points[p], g0) && touches(mo.points[p], g1);
    EXPECT_GE(2 * both, static_cast<int>(sh.points.size())) << "surface " << s;
  }
  std::cout << input << ": " << within << " sheets between a generator and one in its closure\n";
}
TEST_P(HexMeInvariants, NoSheetBetweenAGeneratorAndOneInItsClosure) {
  expect_no_sheet_within_a_closure(test::model_path("hexme/" + GetParam()));
}
TEST_P(BuiltinInvariants, NoSheetBetweenAGeneratorAndOneInItsClosure) { expect_no_sheet_within_a_closure(GetParam()); }

// The fan of triangles around a vertex of a re-meshed sheet covers it once: a fan along the
// border at most 360°, one all round not much more (a saddle of these sheets adds up to ~1.2°;
// a triangle covered twice adds its whole angle), each fan of a pinch vertex on its own. Where three footprints met
// in one triangle and the medial vertex's footprint lay outside it (the hexagonal prism's
// axis end, where the label switches fall on one line), the pieces' fans around it had
// overlapped, one triangle turned over: 421–425° at a border vertex, and two sheets failed
// Poincaré–Hopf by a turn.
namespace {
int overlapping_fans(const MedialObject& mo, double* worst) {
  int count = 0;
  for (const auto& s : mo.surfaces) {
    if (!s.remeshed) continue;
    std::map<int, std::vector<int>> around;  // vertex → its triangles
    for (size_t t = 0; t < s.triangles.size(); ++t)
      for (int k : s.triangles[t]) around[k].push_back(static_cast<int>(t));
    for (const auto& [v, tris] : around) {
      // Fans: the vertex's triangles connected through edges at v.
      std::vector<int> fan(tris.size());
      std::iota(fan.begin(), fan.end(), 0);
      std::function<int(int)> find = [&](int x) { return fan[x] == x ? x : fan[x] = find(fan[x]); };
      for (size_t a = 0; a < tris.size(); ++a)
        for (size_t b = a + 1; b < tris.size(); ++b) {
          int shared = 0;
          for (int x : s.triangles[tris[a]])
            shared += x != v && std::count(s.triangles[tris[b]].begin(), s.triangles[tris[b]].end(), x) > 0;
          if (shared) fan[find(static_cast<int>(a))] = find(static_cast<int>(b));
        }
      std::map<int, double> angle;
      std::map<std::pair<int, int>, int> spokes;  // (fan, other end of an edge at v) → triangles
      for (size_t a = 0; a < tris.size(); ++a) {
        const auto& t = s.triangles[tris[a]];
        const int k = static_cast<int>(std::find(t.begin(), t.end(), v) - t.begin());
        ++spokes[{find(static_cast<int>(a)), t[(k + 1) % 3]}];
        ++spokes[{find(static_cast<int>(a)), t[(k + 2) % 3]}];
        const Vec3& p = mo.points[s.points[v]].position;
        const Vec3 e1 = mo.points[s.points[t[(k + 1) % 3]]].position - p;
        const Vec3 e2 = mo.points[s.points[t[(k + 2) % 3]]].position - p;
        angle[find(static_cast<int>(a))] +=
            std::acos(std::clamp(e1.normalized().dot(e2.normalized()), -1.0, 1.0)) * 180 / M_PI;
      }
      for (const auto& [f, deg] : angle) {
        bool border = false;
        for (const auto& [key, n] : spokes) border = border || (key.first == f && n == 1);
        *worst = std::max(*worst, deg);
        count += deg > (border ? 361 : 375);
      }
    }
  }
  return count;
}

void expect_fans_do_not_overlap(const std::string& input) {
  double worst = 0;
  const int n = overlapping_fans(medial_run(input).medial, &worst);
  std::cout << input << ": widest fan " << worst << " degrees\n";
  EXPECT_EQ(n, 0) << "fans over 360 degrees; widest " << worst;
}

}  // namespace

TEST_P(HexMeInvariants, RemeshedSheetFansCoverTheirVertexOnce) {
  expect_fans_do_not_overlap(test::model_path("hexme/" + GetParam()));
}
TEST_P(BuiltinInvariants, RemeshedSheetFansCoverTheirVertexOnce) { expect_fans_do_not_overlap(GetParam()); }

// The grid that joins sheet strips must report exactly the pairs closer than its cell size,
// each once: checked against all pairs, on clustered points (many per cell, as on a thin
// plate's mid-surface) and on points straddling cell borders at negative coordinates.
TEST(PointGrid, FindsExactlyTheClosePairs) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::vector<Vec3> pts;
  for (int i = 0; i < 600; ++i) pts.emplace_back(unit(rng), unit(rng), 0.05 * unit(rng));
  for (int i = 0; i < 200; ++i) pts.emplace_back(0.3 + 0.01 * unit(rng), -0.2 + 0.01 * unit(rng), 0.0);
  for (double r : {0.02, 0.1, 0.35}) {
    std::set<std::pair<int, int>> found, expected;
    int calls = 0;
    medial::detail::PointGrid(pts, r).for_each_close_pair([&](int i, int j) {
      ++calls;
      EXPECT_LT(i, j);
      found.emplace(i, j);
    });
    for (size_t i = 0; i < pts.size(); ++i)
      for (size_t j = i + 1; j < pts.size(); ++j)
        if ((pts[i] - pts[j]).norm() < r) expected.emplace(static_cast<int>(i), static_cast<int>(j));
    EXPECT_EQ(found, expected) << "r = " << r;
    EXPECT_EQ(calls, static_cast<int>(found.size())) << "a pair reported twice, r = " << r;
    EXPECT_GT(expected.size(), 100u);
  }
}
