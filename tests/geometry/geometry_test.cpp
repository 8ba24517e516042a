// Stage 1: loading, built-in models, boundary model (ids, adjacency, convexity), bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>

#include "core/error.h"
#include "geometry/builtin_models.h"
#include "geometry/geometry.h"
#include "geometry/ruled_faces.h"
#include "test_support.h"

using namespace mhx;
using namespace mhx::geometry;

namespace {

BoundaryModel model_of(const std::string& spec) { return build_boundary_model(load_solid(spec)); }

int count(const BoundaryModel& m, Convexity c) {
  int n = 0;
  for (const auto& e : m.edges) n += !e.degenerate && !e.seam && e.convexity == c;
  return n;
}

/// Expects load_solid(spec) to throw an InputError whose message names `spec` and contains `what`.
void expect_input_error(const std::string& spec, const std::string& what) {
  try {
    load_solid(spec);
    FAIL() << spec << " loaded";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(spec), std::string::npos) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  }
}

std::string temp_file(const std::string& name, const std::string& content) {
  const auto path = test::temp_path(name);
  std::ofstream(path) << content;
  return path.string();
}

}  // namespace

TEST(Geometry, BoxHasAnalyticCountsVolumeAndConvexEdges) {
  const auto m = model_of("builtin:box:lx=6,ly=4,lz=2");
  EXPECT_EQ(m.faces.size(), 6u);
  EXPECT_EQ(m.edges.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_NEAR(m.volume, 48.0, 1e-9);
  EXPECT_NEAR(m.area, 2 * (24 + 12 + 8), 1e-9);
  EXPECT_NEAR(m.diagonal, std::sqrt(36.0 + 16 + 4), 1e-9);
  EXPECT_EQ(count(m, Convexity::Convex), 12);
  for (const auto& e : m.edges) EXPECT_NEAR(e.dihedral_deg, 90, 1e-6);
  for (const auto& f : m.faces) {
    EXPECT_EQ(f.type, SurfaceType::Plane);
    EXPECT_EQ(f.edges.size(), 4u);
    // Outward normal: the face centre minus the box centre points along it.
    EXPECT_GT(f.bbox.center().dot(f.plane_normal), 0);
  }
}

TEST(Geometry, EveryEdgeJoinsTwoFacesAndEulerCharacteristicHolds) {
  // χ = V - E + Σ_faces (1 - holes) = 2 - 2g (seam edges make cylindrical faces discs).
  const std::map<std::string, int> genus = {{"builtin:box", 0},        {"builtin:long_prism", 0},
                                            {"builtin:l_bracket", 0},  {"builtin:plate_boss", 0},
                                            {"builtin:block_hole", 1}, {"builtin:plate_holes", 2},
                                            {"builtin:half_disc", 0},  {"builtin:disc_boss", 0},
                                            {"builtin:plate_cyl_boss", 0}};
  for (const auto& [spec, g] : genus) {
    const auto m = model_of(spec);
    for (const auto& e : m.edges) {
      EXPECT_TRUE(e.faces[0].valid()) << spec;
      EXPECT_TRUE(e.faces[1].valid()) << spec;
    }
    int chi = static_cast<int>(m.vertices.size()) - static_cast<int>(m.edges.size());
    for (const auto& f : m.faces) chi += 2 - f.loops;
    EXPECT_EQ(chi, 2 - 2 * g) << spec;
  }
}

TEST(Geometry, ConcaveEdgesAreFound) {
  EXPECT_EQ(model_of("builtin:l_bracket").concave_edge_count(), 1);
  EXPECT_EQ(model_of("builtin:plate_boss").concave_edge_count(), 4);
  EXPECT_EQ(model_of("builtin:disc_boss").concave_edge_count(), 4);
  EXPECT_EQ(model_of("builtin:plate_cyl_boss").concave_edge_count(), 1);  // the boss's foot circle
  EXPECT_EQ(model_of("builtin:box").concave_edge_count(), 0);
  EXPECT_EQ(model_of("builtin:block_hole").concave_edge_count(), 0);
  const auto l = model_of("builtin:l_bracket");
  for (const auto& e : l.edges)
    if (e.convexity == Convexity::Concave) {
      EXPECT_NEAR(e.dihedral_deg, 270, 1e-6);
    }
}

TEST(Geometry, PentagonalPrismDihedralAngles) {
  const auto m = model_of("builtin:long_prism:n=5");
  int lateral = 0;
  for (const auto& e : m.edges) {
    if (std::abs(e.dihedral_deg - 108) < 1e-6) ++lateral;
    else EXPECT_NEAR(e.dihedral_deg, 90, 1e-6);
  }
  EXPECT_EQ(lateral, 5);
}

TEST(Geometry, EveryBuiltinLoadsWithPositiveVolume) {
  for (const auto& b : builtin_models()) {
    const auto m = model_of("builtin:" + b.name);
    EXPECT_GT(m.volume, 0) << b.name;
    EXPECT_FALSE(m.mesh.triangles.empty()) << b.name;
    double area = 0;
    for (const auto& f : m.faces) area += f.area;
    EXPECT_NEAR(area, m.area, 1e-6 * m.area) << b.name;
  }
}

TEST(Geometry, BoundaryTriangulationEnclosesTheVolume) {
  // Divergence theorem on the outward triangulation: V = Σ (a · (b × c)) / 6.
  for (const auto& spec : {"builtin:box", "builtin:l_bracket", "builtin:block_hole"}) {
    const auto m = model_of(spec);
    double v = 0;
    for (const auto& t : m.mesh.triangles)
      v += m.mesh.points[t[0]].dot(m.mesh.points[t[1]].cross(m.mesh.points[t[2]])) / 6;
    EXPECT_NEAR(v, m.volume, 5e-3 * m.volume) << spec;
  }
}

TEST(Geometry, EveryHexMeModelLoads) {
  for (const auto& list : {test::hexme_generic(), test::hexme_degenerate()})
    for (const auto& f : list) {
      const auto m = model_of(f);
      EXPECT_GT(m.volume, 0) << f;
      EXPECT_GT(m.faces.size(), 0u) << f;
    }
}

TEST(Geometry, ExactProjectionOnABox) {
  const Solid s = load_solid("builtin:box:lx=6,ly=4,lz=2");
  const BoundaryModel m = build_boundary_model(s);
  ExactGeometry exact(s, m);
  const Vec3 p(0.5, 0.25, 0.3);
  int found = 0;
  for (size_t f = 0; f < m.faces.size(); ++f) {
    const auto foot = exact.project_to_face(FaceId(static_cast<int>(f)), p);
    ASSERT_TRUE(foot.has_value());
    EXPECT_FALSE(foot->behind);
    const double plane_d = -(p - m.faces[f].plane_point).dot(m.faces[f].plane_normal);
    EXPECT_NEAR(foot->distance, plane_d, 1e-12);
    ++found;
  }
  EXPECT_EQ(found, 6);
  EXPECT_NEAR(exact.distance_to_boundary(p), 0.7, 1e-9);
  EXPECT_TRUE(exact.is_inside(p));
  EXPECT_FALSE(exact.is_inside(Vec3(4, 0, 0)));
  // A point outside, beyond the top face, is behind it.
  const auto top = exact.project_to_face(FaceId(0), Vec3(0, 0, 0));
  ASSERT_TRUE(top.has_value());
}

// A closed edge (a whole circle: the round boss's foot, the disc's rims) has no ends: a point
// whose nearest point on it is its vertex projects there, at its distance, in both the
// closed-form and OCCT's projections (without a foot there, the footprint of the boss's sheets
// would lose that vertex, and a notch in their mesh bend the partition surface).
TEST(Geometry, ClosedEdgeProjectsOntoItsVertex) {
  int closed = 0;
  for (const char* input : {"builtin:plate_cyl_boss", "builtin:disc"}) {
    SCOPED_TRACE(input);
    const Solid s = load_solid(input);
    const BoundaryModel m = build_boundary_model(s);
    for (const bool analytic : {true, false}) {
      ExactGeometry exact(s, m, ExactGeometryOptions{.analytic_projections = analytic});
      for (size_t e = 0; e < m.edges.size(); ++e) {
        const auto& be = m.edges[e];
        if (be.seam || be.degenerate || be.vertices[0] != be.vertices[1] || be.polyline.size() < 3) continue;
        ++closed;
        const Vec3 v = m.vertices[be.vertices[0].index()].point;
        // Along the circle's axis from its vertex, the vertex is the nearest point of the circle.
        const Vec3 n = (be.polyline[1] - v).cross(be.polyline[2] - v).normalized();
        for (const double d : {1e-3, 0.1}) {
          const auto foot = exact.project_to_edge(EdgeId(static_cast<int>(e)), v + d * n);
          ASSERT_TRUE(foot.has_value()) << "edge " << e << " offset " << d;
          EXPECT_NEAR(foot->distance, d, 1e-9);
          EXPECT_LT((foot->point - v).norm(), 1e-9);
        }
      }
    }
  }
  EXPECT_GE(closed, 4);
}

// The polygon classifier (pcurve polygons plus a grid) must agree with OpenCASCADE's on every
// query, above all next to the border: points near boundary-mesh nodes (many lie on the face's
// edges, arcs included), at offsets from 1e-10 to 1e-2 of the diagonal along the face. The two
// may differ only within OCCT's own tolerance of the border (its "on" band varies by face).
TEST(Geometry, PolygonClassifierAgreesWithOpenCascade) {
  std::vector<std::string> inputs = {"builtin:plate_holes", "builtin:block_hole", "builtin:l_bracket",
                                     "builtin:plate_boss"};
  for (const auto& m : test::hexme_generic()) inputs.push_back(m);
  for (const auto& m : test::hexme_degenerate()) inputs.push_back(m);
  // B-spline copies: every pcurve a B-spline, decided through its lens next to the border.
  for (const char* b : {"builtin:plate_holes", "builtin:block_hole", "builtin:plate_cyl_boss"})
    inputs.push_back(std::string("bsplines:") + b);
  for (const auto& input : inputs) {
    SCOPED_TRACE(input);
    const bool bsplines = input.rfind("bsplines:", 0) == 0;
    const Solid s = bsplines ? transformed(load_solid(input.substr(9)), Transform{.bsplines = true}) : load_solid(input);
    const BoundaryModel m = build_boundary_model(s);
    ExactGeometry fast(s, m), reference(s, m, ExactGeometryOptions{.polygon_classifier = false});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1, 1);
    int compared = 0;
    for (size_t t = 0; t < m.mesh.triangles.size(); ++t) {
      const FaceId f = m.mesh.triangle_face[t];
      for (int corner = 0; corner < 3; ++corner) {
        const Vec3 node = m.mesh.points[m.mesh.triangles[t][corner]];
        for (double scale : {1e-10, 1e-7, 1e-4, 1e-2}) {
          Vec3 d(unit(rng), unit(rng), unit(rng));
          const Vec3 n = fast.face_normal(f, node);
          d -= d.dot(n) * n;  // along the face...
          const Vec3 p = node + scale * m.diagonal * d - 1e-3 * m.diagonal * n;  // ...a little inside
          const auto a = fast.project_to_face(f, p), b = reference.project_to_face(f, p);
          ++compared;
          if (a.has_value() == b.has_value() && (!a || std::abs(a->distance - b->distance) <= 1e-12 * m.diagonal))
            continue;
          // Within the edges' tolerances (1e-7 to 1e-6 in these files) of the border either answer is
          // right (OCCT itself is not consistent there); elsewhere not.
          double border = std::numeric_limits<double>::infinity();
          for (const auto& foot : {a, b})
            if (foot)
              for (EdgeId e : m.faces[f.index()].edges)
                border = std::min(border, fast.distance_to_entity(EntityRef::edge(e), foot->point));
          EXPECT_LE(border, 1e-6 * m.diagonal) << "face " << f.index() << " at " << p.transpose();

        }
      }
    }
    EXPECT_GT(compared, 40);
  }
}

// The closed-form projections (OCCT's elementary extrema without the adaptor around them:
// cylinders, cones, spheres, tori, lines, circles) must give GeomAPI's answers to the last bit,
// so that turning them on changes no result: points all over the bounding box, inside and
// outside, beyond the faces' parameter ranges.
TEST(Geometry, ClosedFormProjectionsAgreeWithExtrema) {
  std::vector<std::string> inputs = {"builtin:plate_holes", "builtin:block_hole", "builtin:disc",
                                     "builtin:plate_cyl_boss"};
  for (const auto& m : test::hexme_generic()) inputs.push_back(m);
  for (const auto& m : test::hexme_degenerate()) inputs.push_back(m);
  int curved_faces = 0, edges_checked = 0, near_range = 0;
  for (const auto& input : inputs) {
    SCOPED_TRACE(input);
    const Solid s = load_solid(input);
    const BoundaryModel m = build_boundary_model(s);
    ExactGeometry fast(s, m, ExactGeometryOptions{.analytic_projections = true});
    ExactGeometry reference(s, m, ExactGeometryOptions{.analytic_projections = false, .nearest_first = false});
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(0, 1);
    const Vec3 lo = m.bbox.min().array() - 0.1 * m.diagonal, span = m.bbox.sizes().array() + 0.2 * m.diagonal;
    auto same = [&](const std::optional<Foot>& a, const std::optional<Foot>& b) {
      if (a.has_value() != b.has_value()) return false;
      return !a || (a->distance == b->distance && a->point == b->point && a->behind == b->behind);
    };
    for (size_t f = 0; f < m.faces.size(); ++f) {
      const auto type = m.faces[f].type;
      if (type == SurfaceType::Plane || type == SurfaceType::Other) continue;
      ++curved_faces;
      for (int k = 0; k < 200; ++k) {
        const Vec3 p = lo + Vec3(unit(rng), unit(rng), unit(rng)).cwiseProduct(span);
        const auto a = fast.project_to_face(FaceId(static_cast<int>(f)), p);
        const auto b = reference.project_to_face(FaceId(static_cast<int>(f)), p);
        EXPECT_TRUE(same(a, b)) << "face " << f << " at " << p.transpose() << ": " << (a ? a->distance : -1) << " vs "
                                << (b ? b->distance : -1);
        EXPECT_EQ(fast.face_normal(FaceId(static_cast<int>(f)), p), reference.face_normal(FaceId(static_cast<int>(f)), p));
      }
      // Feet within 1e-9 of the widened parameter range (GeomAPI widens the face's (u, v) box by
      // 1e-6 of its size and keeps feet up to PConfusion outside it, moving periodic
      // parameters by a period when that brings them in): probes from k·1e-10 inside to
      // k·1e-10 outside each side of the range in u and in v.
      const auto chart = reference.face_chart(FaceId(static_cast<int>(f)));
      if (!chart.wires.empty()) {
        Eigen::Vector2d lo2(1e300, 1e300), hi2(-1e300, -1e300);
        for (const auto& w : chart.wires)
          for (const auto& q : w) lo2 = lo2.cwiseMin(q), hi2 = hi2.cwiseMax(q);
        const Eigen::Vector2d lo_uv(lo2.x() / chart.su, lo2.y() / chart.sv), hi_uv(hi2.x() / chart.su, hi2.y() / chart.sv);
        const Eigen::Vector2d widen = 1e-6 * (hi_uv - lo_uv), mid = 0.5 * (lo_uv + hi_uv);
        for (int axis = 0; axis < 2; ++axis)
          for (int side = 0; side < 2; ++side)
            for (int k = -9; k <= 9; k += 2) {
              Eigen::Vector2d uv = mid;
              uv[axis] = side == 0 ? lo_uv[axis] - widen[axis] - k * 1e-10 : hi_uv[axis] + widen[axis] + k * 1e-10;
              const Eigen::Vector2d q(uv.x() * chart.su, uv.y() * chart.sv);
              const Vec3 x = reference.chart_point(FaceId(static_cast<int>(f)), chart, q);
              const Vec3 n = reference.chart_normal(FaceId(static_cast<int>(f)), chart, q);
              for (double depth : {1e-3, -1e-3}) {
                const Vec3 p = x - depth * m.diagonal * n;
                EXPECT_TRUE(same(fast.project_to_face(FaceId(static_cast<int>(f)), p),
                                 reference.project_to_face(FaceId(static_cast<int>(f)), p)))
                    << "face " << f << " near its parameter range at " << p.transpose();
                EXPECT_EQ(fast.face_normal(FaceId(static_cast<int>(f)), p), reference.face_normal(FaceId(static_cast<int>(f)), p))
                    << "face " << f << " near its parameter range at " << p.transpose();
                ++near_range;
              }
            }
      }
      // Points just inside, next to the face's mesh nodes (many on its border): where the
      // medial stage asks.
      int near = 0;
      for (size_t t = 0; t < m.mesh.triangles.size() && near < 300; ++t) {
        if (m.mesh.triangle_face[t].index() != f) continue;
        for (int corner = 0; corner < 3; ++corner, ++near) {
          const Vec3 node = m.mesh.points[m.mesh.triangles[t][corner]];
          const Vec3 n = reference.face_normal(FaceId(static_cast<int>(f)), node);
          for (double depth : {1e-9, 1e-4, 1e-2, 0.2}) {
            const Vec3 p = node - depth * m.diagonal * n;
            EXPECT_TRUE(same(fast.project_to_face(FaceId(static_cast<int>(f)), p),
                             reference.project_to_face(FaceId(static_cast<int>(f)), p)))
                << "face " << f << " at " << p.transpose();
          }
        }
      }
    }
    for (size_t e = 0; e < m.edges.size(); ++e) {
      if (m.edges[e].degenerate) continue;
      ++edges_checked;
      for (int k = 0; k < 50; ++k) {
        const Vec3 p = lo + Vec3(unit(rng), unit(rng), unit(rng)).cwiseProduct(span);
        const auto a = fast.project_to_edge(EdgeId(static_cast<int>(e)), p);
        const auto b = reference.project_to_edge(EdgeId(static_cast<int>(e)), p);
        EXPECT_TRUE(same(a, b)) << "edge " << e << " at " << p.transpose();
      }
      for (const Vec3& node : m.edges[e].polyline) {  // next to the edge, its ends included
        const Vec3 p = node + 1e-4 * m.diagonal * Vec3(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
        EXPECT_TRUE(same(fast.project_to_edge(EdgeId(static_cast<int>(e)), p),
                         reference.project_to_edge(EdgeId(static_cast<int>(e)), p)))
            << "edge " << e << " at " << p.transpose();
      }
    }
  }
  EXPECT_GT(curved_faces, 10);
  EXPECT_GT(edges_checked, 100);
  EXPECT_GT(near_range, 1000);
}

// A free-form face is projected from the nearest point of its sample grid first, and through
// every extremum only where that foot falls outside the face: both give one answer (to the
// Newton iterations' last digits) on points all over the bounding box and just inside the
// faces: the twisted face of the flipping prism, and copies of built-ins with every face stored
// as a B-spline (trimmed ones among them: the plate's holes). From the nearest foot of a nearby
// point, the local search finds that answer too.
TEST(Geometry, NearestFirstAgreesWithEveryExtremum) {
  std::vector<std::pair<std::string, bool>> inputs = {{"builtin:flip_prism", false}};
  for (const char* b : {"builtin:plate_holes", "builtin:block_hole", "builtin:plate_cyl_boss", "builtin:l_bracket"})
    inputs.emplace_back(b, true);
  int compared = 0, local = 0, faces = 0;
  for (const auto& [input, bsplines] : inputs) {
    SCOPED_TRACE(input);
    const Solid s = bsplines ? transformed(load_solid(input), Transform{.bsplines = true}) : load_solid(input);
    const BoundaryModel m = build_boundary_model(s);
    ExactGeometry fast(s, m, ExactGeometryOptions{.nearest_first = true});
    ExactGeometry reference(s, m, ExactGeometryOptions{.nearest_first = false});
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> unit(0, 1);
    const Vec3 lo = m.bbox.min().array() - 0.1 * m.diagonal, span = m.bbox.sizes().array() + 0.2 * m.diagonal;
    auto expect_same = [&](FaceId f, const Vec3& p) {
      const auto a = fast.project_to_face(f, p), b = reference.project_to_face(f, p);
      ++compared;
      ASSERT_EQ(a.has_value(), b.has_value()) << "face " << f.index() << " at " << p.transpose();
      if (!a) return;
      EXPECT_NEAR(a->distance, b->distance, 1e-12 * m.diagonal) << "face " << f.index() << " at " << p.transpose();
      EXPECT_LT((a->point - b->point).norm(), 1e-9 * m.diagonal) << "face " << f.index() << " at " << p.transpose();
      EXPECT_EQ(a->behind, b->behind);
    };
    for (size_t fi = 0; fi < m.faces.size(); ++fi) {
      const FaceId f(static_cast<int>(fi));
      if (!fast.has_local_search(f)) continue;
      ++faces;
      for (int k = 0; k < 200; ++k) expect_same(f, lo + Vec3(unit(rng), unit(rng), unit(rng)).cwiseProduct(span));
      for (size_t t = 0, near = 0; t < m.mesh.triangles.size() && near < 300; ++t) {
        if (m.mesh.triangle_face[t] != f) continue;
        for (int corner = 0; corner < 3; ++corner, ++near) {
          const Vec3 node = m.mesh.points[m.mesh.triangles[t][corner]];
          const Vec3 n = reference.face_normal(f, node);
          for (double depth : {1e-4, 1e-2, 0.2}) expect_same(f, node - depth * m.diagonal * n);
          // The local search from the foot of a point 1e-3 of the diagonal away.
          const Vec3 p = node - 0.05 * m.diagonal * n, q = p + 1e-3 * m.diagonal * Vec3(0.6, -0.48, 0.64);
          const auto start = reference.project_to_face(f, q), want = reference.project_to_face(f, p);
          // Only a start in the answer's basin: the distance is 1-Lipschitz, so the nearest
          // foot's distance moved by at most 1e-3 (a foot farther is another critical point,
          // from which the local search rightly stays there).
          if (!start || !want || std::abs(start->distance - want->distance) > 1.001e-3 * m.diagonal) continue;
          const auto got = fast.project_to_face_from(f, p, start->uv);
          if (!got) continue;  // allowed: the caller then searches globally
          ++local;
          EXPECT_NEAR(got->distance, want->distance, 1e-12 * m.diagonal) << "face " << f.index() << " at " << p.transpose();
          EXPECT_LT((got->point - want->point).norm(), 1e-9 * m.diagonal) << "face " << f.index();
        }
      }
    }
  }
  std::cout << faces << " free-form faces, " << compared << " projections, " << local << " local searches\n";
  EXPECT_GE(faces, 20);
  EXPECT_GT(compared, 10000);
  EXPECT_GT(local, 1000);
}

TEST(Geometry, BadInputGivesOneClearLine) {
  expect_input_error("/nonexistent/part.step", "file not found");
  expect_input_error(temp_file("empty.step", ""), "empty");
  expect_input_error(temp_file("garbage.step", "this is not a STEP file\n\x01\x02"), "STEP");
  expect_input_error(temp_file("garbage.iges", "garbage"), "IGES");
  expect_input_error(temp_file("garbage.brep", "garbage"), "BREP");
  expect_input_error(temp_file("part.txt", "solid"), "unknown file type");
  for (const char* f : {"empty.step", "garbage.step", "garbage.iges", "garbage.brep", "part.txt"})
    std::filesystem::remove(test::temp_path(f));
  expect_input_error("builtin:nosuchmodel", "unknown built-in model");
  expect_input_error("builtin:box:lx=-1", "positive");
  expect_input_error("builtin:box:depth=3", "no parameter 'depth'");
  expect_input_error("builtin:box:lx=abc", "not a number");
  expect_input_error("builtin:box:lx=1e-5,ly=1e-5,lz=1e-5", "too small");
  expect_input_error("builtin:box:lx=1e-9,ly=1,lz=1", "could not build");
  expect_input_error("builtin:box:lx=1e9,ly=1e9,lz=1e9", "too large");
  expect_input_error(test::model_path("bad/open_shell.step"), "open shell");
  expect_input_error(test::model_path("bad/two_solids.step"), "2 solids");
}

// The strips of one id that lie on one plane become planar faces, all or none: a bent
// surface's strips all stay ruled, even its flat ones (docs/decisions.md: planar faces one by
// one split faster but gave inverted hexes).
TEST(RuledFaces, PlanarFacesAllOrNoneOfAnId) {
  using V = Eigen::Vector3d;
  const RuledStrip triangle{{V(0, 0, 1), V(1, 0, 0)}, {V(1, 0, 1), V(1, 0, 0)}, 0};  // collapsed end
  const RuledStrip twisted{{V(0, 0, 1), V(0, 1, 1)}, {V(0, 0, 0), V(0.3, 1, 0)}, 0};
  const RuledStrip flat_quad{{V(0, 0, 1), V(0, 0, 2)}, {V(1, 0, 1), V(1, 0, 2)}, 0};
  int skipped = -1;
  const FaceSet bent = make_ruled_faces({triangle, twisted, flat_quad}, &skipped, 1e-3);
  EXPECT_EQ(skipped, 0);
  ASSERT_EQ(bent.size(), 3u);
  EXPECT_EQ(bent.invalid(), 0);
  EXPECT_EQ(bent.planar(), 0);
  // The triangle and the quad on y = 0 as one id: both planar, their areas adding up.
  RuledStrip t2 = triangle, q2 = flat_quad;
  t2.id = q2.id = 1;
  const FaceSet flat = make_ruled_faces({t2, q2}, nullptr, 1e-3);
  EXPECT_EQ(flat.planar(), 2);
  EXPECT_NEAR(flat.area(), 0.5 + 1.0, 1e-9);
  EXPECT_EQ(make_ruled_faces({t2, q2}, nullptr, 0).planar(), 0);
}

// A fan (a strip whose boundary line is one point to within the tolerance: a medial line's
// strip onto a concave edge it touches at one place) is the planar triangles from the medial
// line's segments to that point, all from the one strip; a ruled face there would have an
// edge shorter than the splitter's fuzzy value. Above the tolerance it stays one ruled face.
TEST(RuledFaces, FanOntoOnePointIsPlanarTriangles) {
  using V = Eigen::Vector3d;
  const V apex(0, 0, 0);
  RuledStrip fan;
  fan.id = 3;
  fan.a = {V(1, 0, 1), V(1, 1, 1.2), V(0, 1.5, 1.5), V(-1, 1, 1.1)};  // bent: on no plane
  const double spread = 2e-4;
  for (size_t i = 0; i < fan.a.size(); ++i) fan.b.push_back(apex + V(spread * i / 3.0, 0, 0));
  const FaceSet faces = make_ruled_faces({fan}, nullptr, 1e-3);
  ASSERT_EQ(faces.size(), 3u);
  EXPECT_EQ(faces.planar(), 3);
  EXPECT_EQ(faces.invalid(), 0);
  double area = 0;
  const V mid = apex + V(spread / 2, 0, 0);
  for (size_t i = 0; i + 1 < fan.a.size(); ++i) area += 0.5 * (fan.a[i + 1] - fan.a[i]).cross(mid - fan.a[i]).norm();
  EXPECT_NEAR(faces.area(), area, 1e-9 * area);
  for (size_t i = 0; i < faces.size(); ++i) {
    EXPECT_EQ(faces.id(i), 3);
    EXPECT_EQ(faces.strip(i), 0);
  }
  // Feet spread over more than the tolerance: a ruled face.
  RuledStrip wide = fan;
  for (size_t i = 0; i < wide.b.size(); ++i) wide.b[i] = apex + V(0.01 * i, 0, 0);
  const FaceSet ruled = make_ruled_faces({wide}, nullptr, 1e-3);
  ASSERT_EQ(ruled.size(), 1u);
  EXPECT_EQ(ruled.planar(), 0);
}

// The default hex size follows the equivalent diagonal: for a box it is the box's diagonal,
// and it stays when the solid turns (the bounding box's does not).
TEST(Normalisation, EquivalentDiagonalIsTheBoxDiagonalAndStaysWhenTheSolidTurns) {
  EXPECT_NEAR(equivalent_diagonal(load_solid("builtin:box:lx=6,ly=4,lz=2")), std::sqrt(36.0 + 16 + 4), 1e-9);
  Transform turn;
  turn.axis = Eigen::Vector3d(1, 2, 3).normalized();
  turn.angle = 0.7;
  for (const std::string& spec : test::builtin_specs()) {
    const Solid solid = load_solid(spec);
    const Solid turned = transformed(solid, turn);
    const double d = equivalent_diagonal(solid);
    EXPECT_NEAR(equivalent_diagonal(turned), d, 1e-7 * d) << spec;
    if (spec == "builtin:box")
      EXPECT_GT(build_boundary_model(turned).diagonal, 1.1 * build_boundary_model(solid).diagonal);
  }
}

// The stages' copy is exact and mapped back: a part in the working range near the origin is left
// as it is; scaled far out of the range (2^±12) or moved far away, it is scaled by a power of two
// to an equivalent diagonal within a factor √2 of kNormalisedDiagonal and moved near the origin,
// and its volume and vertices map back onto the model's.
TEST(Normalisation, NormalisedSolidIsAnExactCopyMappedBack) {
  for (const std::string& spec : {std::string("builtin:block_hole"), std::string("builtin:flip_prism")}) {
    const Solid solid = load_solid(spec);
    EXPECT_TRUE(normalised(solid).normalisation.identity()) << spec;
    for (const Transform& t : {Transform{4096, Eigen::Vector3d::UnitZ(), 0, Eigen::Vector3d::Zero(), false},
                               Transform{1.0 / 4096, Eigen::Vector3d::UnitZ(), 0, Eigen::Vector3d::Zero(), false},
                               Transform{1, Eigen::Vector3d::UnitZ(), 0, Eigen::Vector3d(3e5, -2e5, 1e5), false}}) {
      const Solid model = transformed(solid, t);
      const Solid n = normalised(model);
      const BoundaryModel a = build_boundary_model(model), b = build_boundary_model(n);
      const double s = n.normalisation.scale;
      EXPECT_EQ(std::exp2(std::round(std::log2(s))), s) << spec;
      if (t.scale != 1) {
        EXPECT_GE(b.equivalent_diagonal, kNormalisedDiagonal / std::sqrt(2.0) - 1e-9) << spec;
        EXPECT_LE(b.equivalent_diagonal, kNormalisedDiagonal * std::sqrt(2.0) + 1e-9) << spec;
      } else {
        EXPECT_EQ(s, 1) << spec;
        EXPECT_LE(n.normalisation.to_model(Vec3::Zero()).norm(), 1e6) << spec;  // moved near the origin
        EXPECT_LE((n.normalisation.centre - t.shift).norm(), 2 * b.equivalent_diagonal) << spec;
      }
      EXPECT_NEAR(n.normalisation.to_model(b.volume, 3), a.volume, 1e-9 * a.volume) << spec;
      ASSERT_EQ(a.vertices.size(), b.vertices.size());
      for (size_t v = 0; v < a.vertices.size(); ++v)
        EXPECT_LE((n.normalisation.to_model(b.vertices[v].point) - a.vertices[v].point).norm(), 1e-12 * a.diagonal)
            << spec << " vertex " << v;
    }
  }
}
