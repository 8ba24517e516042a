// Stage 2 on the built-in models: the analytic topology of boxes, prisms and plates, clean
// re-meshed sheets, exact sheet regions, determinism.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include "core/error.h"
#include "geometry/geometry.h"
#include "medial/validate.h"
#include "pipeline_cache.h"
#include "test_support.h"
#include "medial_checks.h"

using namespace mhx;
using namespace mhx::medial;
using mhx::test::medial_run;
using mhx::test::faces_of;

namespace {

/// Smallest angle of a triangle, degrees.
double min_angle_deg(const Vec3& a, const Vec3& b, const Vec3& c) {
  auto ang = [](const Vec3& p, const Vec3& q, const Vec3& r) {
    return std::acos(std::clamp((q - p).normalized().dot((r - p).normalized()), -1.0, 1.0)) * 180 / M_PI;
  };
  return std::min({ang(a, b, c), ang(b, c, a), ang(c, a, b)});
}

}  // namespace

TEST(MedialTopology, BoxHas13Surfaces12Edges4Vertices) {
  const auto& run = medial_run("builtin:box:lx=6,ly=4,lz=2");
  const auto& mo = run.medial;
  EXPECT_EQ(mo.surfaces.size(), 13u);
  EXPECT_EQ(mo.edges.size(), 12u);
  ASSERT_EQ(mo.vertices.size(), 4u);
  for (const auto& v : mo.vertices) {
    EXPECT_EQ(faces_of(mo, v.generators).size(), 4u);
    EXPECT_NEAR(test::in_model(run, mo.points[v.point].radius), 1.0, 1e-9);
    // At (±2, ±1, 0): touching top, bottom and the two nearest sides.
    const Vec3 p = test::in_model(run, mo.points[v.point].position);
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
      const Vec3 x = test::in_model(run, mo.points[p].position);
      on_axis = on_axis && std::hypot(x.x(), x.y()) < 1e-6;
    }
    if (!on_axis) continue;
    ++axial;
    const auto faces = faces_of(mo, e.generators);
    EXPECT_EQ(faces.size(), 3u);
    for (int f : faces) EXPECT_LT(std::abs(run.boundary.faces[f].plane_normal.z()), 1e-9) << "a side face";
    // Inradius of a triangle with circumradius 1 is 1/2.
    for (int p : e.polyline) EXPECT_NEAR(test::in_model(run, mo.points[p].radius), 0.5, 1e-9);
    EXPECT_GT(test::in_model(run, e.length), 6 - 2 * 0.5 - 1e-6);
  }
  EXPECT_EQ(axial, 1);
}

TEST(MedialTopology, ThinPlateHasOneMidSurfaceBetweenItsLargeFaces) {
  const auto& run = medial_run("builtin:box:lx=10,ly=8,lz=0.5");
  const auto& mo = run.medial;
  int mid = 0;
  for (const auto& s : mo.surfaces) {
    const auto& fa = run.boundary.faces[mo.generators[s.generators[0].index()].members[0]];
    const auto& fb = run.boundary.faces[mo.generators[s.generators[1].index()].members[0]];
    if (std::abs(fa.plane_normal.z()) > 0.99 && std::abs(fb.plane_normal.z()) > 0.99) {
      ++mid;
      for (int p : s.points) EXPECT_NEAR(test::in_model(run, mo.points[p].position).z(), 0.0, 1e-9);
      // The mid-surface spans the plate but for a band of width = half thickness at the rim.
      EXPECT_NEAR(test::in_model(run, s.area, 2), (10 - 0.5) * (8 - 0.5), 0.1 * 9.5 * 7.5);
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
    const auto& fa = run.boundary.faces[mo.generators[s.generators[0].index()].members[0]];
    const auto& fb = run.boundary.faces[mo.generators[s.generators[1].index()].members[0]];
    if (std::abs(fa.plane_normal.z()) > 0.99 && std::abs(fb.plane_normal.z()) > 0.99) {
      EXPECT_NEAR(test::in_model(run, s.area, 2), 4.0 * 2.0, 8e-9);  // |x| <= 2, |y| <= 1 at z = 0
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
    for (const GeneratorId g : s.generators) with_edge += mo.generators[g.index()].kind == EntityKind::Edge;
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
    const int n = (mo.generators[s.generators[0].index()].kind == EntityKind::Edge) +
                  (mo.generators[s.generators[1].index()].kind == EntityKind::Edge);
    edge_face += n == 1;
    edge_edge += n == 2;
  }
  EXPECT_EQ(edge_face, 4);
  EXPECT_EQ(edge_edge, 4);
}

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
