// Stage 2 invariants on every model of the binary's set: radius = exact distance to the boundary,
// touching vectors of length radius ending on the entity they name, planar bisectors planar,
// re-meshed sheet borders that meet something, fans that cover their vertex once, and no sheet
// between a generator and one in its closure.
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
  // (a notch can bend a partition surface).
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
    const auto& ga = mo.generators[surf.generators[0].index()];
    const auto& gb = mo.generators[surf.generators[1].index()];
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

// Between a generator and one in its closure (a concave edge and the corner at its end, a
// face and its concave edge) there is no sheet: where the nearest point passes from one to the
// other, the ball touches both at one foot (s10o: its wedge's concave edge z = 5 and the corner
// at the sphere's centre, the wedge face and its two concave edges). Such a sheet would be a
// strip in a plane where the sheets of other generators change their nearest entity smoothly,
// sending streamlines across the solid. A sheet between such generators would have to touch
// them at two feet at most of its points.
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
    const Generator &g0 = mo.generators[sh.generators[0].index()], &g1 = mo.generators[sh.generators[1].index()];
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


class MedialOnEveryModel : public ::testing::TestWithParam<std::string> {};

TEST_P(MedialOnEveryModel, RadiusTouchingVectorsPlanarity) { check_invariants(GetParam()); }

TEST_P(MedialOnEveryModel, RemeshedSheetBordersMeetSomething) {
  // The rectangular bosses' corner sheets end next to the Voronoi fans of their concave edges.
  const bool boss = GetParam() == "builtin:plate_boss" || GetParam() == "builtin:disc_boss";
  expect_sheet_borders_meet(GetParam(), boss ? 2.5 : 1.5);
}

TEST_P(MedialOnEveryModel, NoSheetBetweenAGeneratorAndOneInItsClosure) { expect_no_sheet_within_a_closure(GetParam()); }

TEST_P(MedialOnEveryModel, RemeshedSheetFansCoverTheirVertexOnce) { expect_fans_do_not_overlap(GetParam()); }

INSTANTIATE_TEST_SUITE_P(Models, MedialOnEveryModel, ::testing::ValuesIn(test::models()),
                         [](const auto& info) { return test::model_name(info.param); });
