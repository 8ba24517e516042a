// Stages 3–4: frames fitted to touching vectors, cross fields (Poincaré–Hopf on every surface),
// and singularity lines on the paper's own cases.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "network/singularities.h"
#include "test_support.h"

using namespace mhx;

namespace {

const app::FieldsRun& fields_run(const std::string& input) {
  static std::map<std::string, app::FieldsRun> cache;
  auto it = cache.find(input);
  if (it == cache.end()) {
    app::FieldsOptions opt;
    opt.medial.check_stride = 50;
    it = cache.emplace(input, app::run_fields(input, opt, {})).first;
  }
  return it->second;
}

std::vector<std::string> all_inputs() {
  std::vector<std::string> in = test::builtin_specs();
  for (const auto& m : test::hexme_generic()) in.push_back(test::model_path("hexme/" + m));
  return in;
}

/// Whether a sheet mesh is a clean oriented manifold: no edge used twice the same way.
bool oriented_manifold(const medial::MedialSurface& s) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k)
      if (++uses[{t[k], t[(k + 1) % 3]}] > 1) return false;
  return true;
}

int count(const network::Singularities& s, network::SingularityType type, int index) {
  int n = 0;
  for (const auto& l : s.lines) n += l.type == type && l.index == index;
  return n;
}

}  // namespace

class FieldsOnEveryModel : public ::testing::TestWithParam<std::string> {};

// Σ indices = χ − (turning of the border tangent − turning of the cross)/2π, surface by
// surface; a field is skipped only on a sheet whose stage-2 mesh is not a clean manifold.
TEST_P(FieldsOnEveryModel, PoincareHopfHoldsOnEverySurface) {
  const auto& run = fields_run(GetParam());
  const auto& mo = run.medial.medial;
  int computed = 0;
  for (size_t s = 0; s < mo.surfaces.size(); ++s) {
    const auto& f = run.crossfield.surfaces[s];
    if (!f.failure.empty()) {
      EXPECT_TRUE(!mo.surfaces[s].remeshed || !oriented_manifold(mo.surfaces[s]))
          << "surface " << s << " failed on a clean mesh: " << f.failure;
      continue;
    }
    ++computed;
    EXPECT_LT(f.index_defect, 1e-9) << "surface " << s;
    int sum = 0;
    for (int i : f.index) sum += i;
    EXPECT_NEAR(sum / 4.0, f.euler - f.boundary_term, 1e-9) << "surface " << s;
    // The boundary term is a whole number of quarter turns.
    EXPECT_NEAR(4 * f.boundary_term, std::round(4 * f.boundary_term), 1e-9) << "surface " << s;
  }
  EXPECT_GT(computed, static_cast<int>(mo.surfaces.size()) * 2 / 3);
  EXPECT_LT(run.crossfield.max_index_defect, 1e-9);
}

// Every sheet mesh is an oriented manifold (stage 2 leaves out the triangles that are not),
// so every surface gets a field.
TEST_P(FieldsOnEveryModel, EverySurfaceHasAField) {
  const auto& run = fields_run(GetParam());
  for (size_t s = 0; s < run.crossfield.surfaces.size(); ++s)
    EXPECT_EQ(run.crossfield.surfaces[s].failure, "") << "surface " << s;
}

// Sheet meshes leave stage 2 as oriented manifolds.
TEST_P(FieldsOnEveryModel, SheetMeshesAreOrientedManifolds) {
  const auto& mo = fields_run(GetParam()).medial.medial;
  for (size_t s = 0; s < mo.surfaces.size(); ++s) EXPECT_TRUE(oriented_manifold(mo.surfaces[s])) << "surface " << s;
}

// Crosses are unit, tangent to their surface and orthogonal; fixed ones come from frames.
TEST_P(FieldsOnEveryModel, CrossesAreTangentOrthonormal) {
  const auto& run = fields_run(GetParam());
  for (const auto& f : run.crossfield.surfaces) {
    if (!f.failure.empty()) continue;
    for (size_t i = 0; i < f.theta.size(); ++i) {
      const auto c = f.cross(static_cast<int>(i));
      EXPECT_NEAR(c[0].norm(), 1, 1e-9);
      EXPECT_NEAR(c[0].dot(c[1]), 0, 1e-9);
      EXPECT_NEAR(c[0].dot(f.normal[i]), 0, 1e-9);
    }
  }
}

// Every Type-2 line runs from one boundary face of its surface, through the singular point,
// to the other, along touching vectors: both ends at the same distance (the radius).
TEST_P(FieldsOnEveryModel, TypeTwoLinesSpanTheirSurface) {
  const auto& run = fields_run(GetParam());
  geometry::ExactGeometry exact(run.medial.solid, run.medial.boundary);
  for (const auto& l : run.singularities.lines) {
    if (l.type != network::SingularityType::Type2) continue;
    ASSERT_EQ(l.polyline.size(), 3u);
    const double ra = (l.polyline[0] - l.polyline[1]).norm(), rb = (l.polyline[2] - l.polyline[1]).norm();
    EXPECT_NEAR(ra, rb, 0.05 * (ra + rb) + 1e-9);
    EXPECT_LT(exact.distance_to_boundary_fast(l.polyline[0]), 1e-9 * run.medial.boundary.diagonal);
    EXPECT_LT(exact.distance_to_boundary_fast(l.polyline[2]), 1e-9 * run.medial.boundary.diagonal);
  }
}

INSTANTIATE_TEST_SUITE_P(Fields, FieldsOnEveryModel, ::testing::ValuesIn(all_inputs()),
                         [](const auto& info) {
                           std::string n = std::filesystem::path(info.param).stem().string();
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// Paper Fig. 9: a short triangular prism has one negative Type-2 line, a pentagonal one positive.
TEST(Singularities, ShortPrisms) {
  const auto& tri = fields_run("builtin:short_prism").singularities;
  EXPECT_EQ(tri.lines.size(), 1u);
  EXPECT_EQ(count(tri, network::SingularityType::Type2, +1), 1);
  const auto& pent = fields_run("builtin:short_prism:n=5").singularities;
  EXPECT_EQ(pent.lines.size(), 1u);
  EXPECT_EQ(count(pent, network::SingularityType::Type2, -1), 1);
  // The singular point is at the centre of the mid-surface.
  for (const auto* s : {&tri, &pent}) {
    ASSERT_EQ(s->lines.size(), 1u);
    const auto& mid = s->lines[0].polyline[1];
    EXPECT_LT(std::hypot(mid.x(), mid.y()), 0.1);
  }
}

// Paper Fig. 8: a long prism's central medial edge carries one Type-1 line: negative for a
// triangle, positive for a pentagon; it runs along the axis.
TEST(Singularities, LongPrisms) {
  for (const auto& [input, index] : {std::pair{"builtin:long_prism", +1}, std::pair{"builtin:long_prism:n=5", -1}}) {
    SCOPED_TRACE(input);
    const auto& run = fields_run(input);
    const auto& s = run.singularities;
    ASSERT_EQ(s.lines.size(), 1u);
    EXPECT_EQ(count(s, network::SingularityType::Type1, index), 1);
    const auto& l = s.lines[0];
    ASSERT_TRUE(l.edge.valid());
    for (const auto& p : l.polyline) EXPECT_LT(std::hypot(p.x(), p.y()), 1e-6);
    // The edge carrying it touches the side faces only (three or five of them).
    const auto& e = run.medial.medial.edges[l.edge.index()];
    EXPECT_EQ(static_cast<int>(e.generators.size()), index > 0 ? 3 : 5);
  }
}

// A box needs no singularity; a thin half-disc plate needs two negative ones (paper Fig. 10).
TEST(Singularities, BoxAndHalfDisc) {
  EXPECT_TRUE(fields_run("builtin:box").singularities.lines.empty());
  const auto& hd = fields_run("builtin:half_disc").singularities;
  EXPECT_EQ(hd.lines.size(), 2u);
  EXPECT_EQ(count(hd, network::SingularityType::Type2, +1), 2);
}

// Paper Fig. 5 (left): frames fit the touching vectors and are not turned to follow medial
// edges. On a box, every frame is the box's own (axes along x, y, z), also on the diagonal
// medial edges towards the corners; the crosses on the mid-surface's border are therefore at
// 45° to those diagonal edges, and no singularity appears.
TEST(Frames, BoxFramesFollowTheFacesNotTheMedialEdges) {
  const auto& run = fields_run("builtin:box");
  for (const auto& f : run.frames.frames) {
    if (!f.determined) continue;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d a = f.axes.col(k).cwiseAbs();
      EXPECT_NEAR(a.maxCoeff(), 1.0, 1e-6) << "frame at point " << f.point;
    }
  }
  // Some medial edges of the box are diagonal: not along any axis.
  const auto& mo = run.medial.medial;
  int diagonal = 0;
  for (const auto& e : mo.edges) {
    const Eigen::Vector3d d =
        (mo.points[e.polyline.back()].position - mo.points[e.polyline.front()].position).normalized().cwiseAbs();
    diagonal += d.maxCoeff() < 0.99;
  }
  EXPECT_GT(diagonal, 0);
}

// At a box's medial vertex the ball touches four faces; its frame is the box's.
TEST(Frames, FitToTouchingVectors) {
  const auto& run = fields_run("builtin:box");
  const auto& mo = run.medial.medial;
  ASSERT_FALSE(mo.vertices.empty());
  for (const auto& v : mo.vertices) {
    const int fi = run.frames.frame_of_point[v.point];
    ASSERT_GE(fi, 0);
    EXPECT_TRUE(run.frames.frames[fi].determined);
    EXPECT_LT(frames::frame_distance(run.frames.frames[fi].sh, frames::sh_reference_frame()), 1e-6);
  }
  // On the long triangular prism's axis, one frame axis is along the axis (z).
  const auto& lp = fields_run("builtin:long_prism");
  for (const auto& l : lp.singularities.lines) {
    const auto& e = lp.medial.medial.edges[l.edge.index()];
    for (size_t k = 1; k + 1 < e.polyline.size(); ++k) {
      const auto& f = lp.frames.frames[lp.frames.frame_of_point[e.polyline[k]]];
      EXPECT_NEAR(f.axes.cwiseAbs().row(2).maxCoeff(), 1.0, 1e-6);
    }
  }
}

// The frame-turning index about a line on hand-made touching vectors.
TEST(Singularities, FrameTurningIndex) {
  const double pi = std::acos(-1.0);
  auto point_with = [&](const std::vector<Eigen::Vector3d>& dirs) {
    medial::MedialPoint p;
    p.radius = 1;
    for (size_t i = 0; i < dirs.size(); ++i)
      p.touches.push_back({EntityRef::face(FaceId(static_cast<int>(i))), dirs[i].normalized()});
    return p;
  };
  auto directions = [](const medial::MedialPoint& p) {
    std::vector<std::vector<Eigen::Vector3d>> d;
    for (const auto& t : p.touches) d.push_back({t.vector.normalized()});
    return d;
  };
  for (const auto& [n, expected] : {std::pair{3, +1}, std::pair{4, 0}, std::pair{5, -1}, std::pair{6, -2}}) {
    std::vector<Eigen::Vector3d> dirs;
    for (int k = 0; k < n; ++k) dirs.emplace_back(std::cos(2 * pi * k / n + 0.3), std::sin(2 * pi * k / n + 0.3), 0);
    const auto p = point_with(dirs);
    EXPECT_EQ(network::frame_turning_index(p, directions(p), Eigen::Vector3d::UnitZ()), expected) << n << " faces";
  }
  // A cube corner seen along its diagonal: three faces at 120° around the line, but no turn.
  const auto corner = point_with({-Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ()});
  EXPECT_EQ(network::frame_turning_index(corner, directions(corner), Eigen::Vector3d(1, 1, 1)), 0);
  // Three faces seen across a seam of a box (up, down, side): no turn.
  const auto seam = point_with({Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()});
  EXPECT_EQ(network::frame_turning_index(seam, directions(seam), Eigen::Vector3d::UnitY()), 0);
}

// Surfaces with holes (the plate with holes' mid-surface) get a field, and the failed ones
// are named with a reason.
TEST(CrossField, SurfacesWithHolesAndFailures) {
  const auto& run = fields_run("builtin:plate_holes");
  int holes = 0;
  for (const auto& f : run.crossfield.surfaces) {
    EXPECT_TRUE(f.failure.empty()) << f.failure;
    holes += f.loops > 1;
  }
  EXPECT_GT(holes, 0);
  EXPECT_TRUE(run.medial.report["crossfield"]["failed_surfaces"].empty());
  // The report lists exactly the surfaces without a field, each with its id and a reason
  // (on the plate with a boss, whatever that list holds).
  const auto& pb = fields_run("builtin:plate_boss");
  const auto& listed = pb.medial.report["crossfield"]["failed_surfaces"];
  std::vector<int> failed;
  for (size_t s = 0; s < pb.crossfield.surfaces.size(); ++s)
    if (!pb.crossfield.surfaces[s].failure.empty()) failed.push_back(static_cast<int>(s));
  ASSERT_EQ(listed.size(), failed.size());
  for (size_t k = 0; k < failed.size(); ++k) {
    EXPECT_EQ(listed[k]["surface"].get<int>(), failed[k]);
    EXPECT_EQ(listed[k]["reason"].get<std::string>(), pb.crossfield.surfaces[failed[k]].failure);
  }
  // A mesh that is not an oriented manifold (an edge used twice the same way) is refused with
  // a reason, not solved on.
  medial::MedialObject mo;
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                   Eigen::Vector3d(0, -1, 0.5)}) {
    medial::MedialPoint p;
    p.position = x;
    mo.points.push_back(p);
  }
  medial::MedialSurface bad;
  bad.points = {0, 1, 2, 3};
  bad.triangles = {{0, 1, 2}, {0, 1, 3}};
  mo.surfaces.push_back(bad);
  frames::FrameSet fs;
  fs.frame_of_point.assign(mo.points.size(), -1);
  const auto f = crossfield::compute_surface_cross_field(mo, MedialSurfaceId(0), fs);
  EXPECT_NE(f.failure.find("not an oriented manifold"), std::string::npos) << f.failure;
}

// Paper Fig. 7: along the flip prism's central medial edge the angle between the touching
// vectors of the bottom and the twisted face passes 135° at mid-length (b = 45°). There the
// frames flip: the positive Type-1 line carried by the edge (two angles under 45°: 140°, 140°,
// 80° between the touching vectors) leaves it and enters the surface between those two faces.
TEST(Singularities, FlipPrismLineEntersWhereTheFramesFlip) {
  const auto& run = fields_run("builtin:flip_prism");
  const auto& mo = run.medial.medial;
  const auto& b = run.medial.boundary;
  std::vector<const network::SingularityLine*> entering, carried;
  for (const auto& l : run.singularities.lines) {
    if (l.type != network::SingularityType::Type1) continue;
    (l.surface.valid() ? entering : carried).push_back(&l);
  }
  ASSERT_EQ(entering.size(), 1u);
  const auto& in = *entering[0];
  EXPECT_TRUE(in.positive());
  EXPECT_NEAR(in.polyline.front().z(), 3.0, 0.3);  // where b = 45°, halfway along
  EXPECT_GT(in.polyline.size(), 3u);               // traced into the surface
  // The surface lies between the bottom (the plane y = 0) and the twisted face.
  const auto& s = mo.surfaces[in.surface.index()];
  std::vector<geometry::SurfaceType> types;
  for (int g : s.generators) {
    ASSERT_EQ(mo.generators[g].kind, EntityKind::Face);
    types.push_back(b.faces[mo.generators[g].members[0]].type);
  }
  std::sort(types.begin(), types.end());
  EXPECT_EQ(types[0], geometry::SurfaceType::Plane);
  EXPECT_NE(types[1], geometry::SurfaceType::Plane);
  // The edge carries the positive line up to there, and nothing beyond.
  ASSERT_EQ(carried.size(), 1u);
  EXPECT_TRUE(carried[0]->positive());
  EXPECT_EQ(carried[0]->edge, in.edge);
  double zmax = 0;
  for (const auto& p : carried[0]->polyline) zmax = std::max(zmax, p.z());
  EXPECT_NEAR(zmax, 3.0, 0.3);
}

// A disk whose border passes twice through one vertex (a 3×3 grid of squares without the
// middle one, cut open along one edge from the hole to the outside), with that vertex first:
// the border is one loop, χ = 1, and Poincaré–Hopf holds. Without frames, one vertex is
// fixed (the field is defined up to a rotation).
TEST(CrossField, BorderThroughOneVertexTwice) {
  medial::MedialObject mo;
  // Vertex ids: the pinch vertex (grid point (1,1)) is 0; the cut duplicates grid point (0,1).
  std::map<std::pair<int, int>, int> id;
  auto add = [&](int i, int j) {
    id[{i, j}] = static_cast<int>(mo.points.size());
    medial::MedialPoint p;
    p.position = Eigen::Vector3d(i, j, 0);
    p.radius = 1;
    mo.points.push_back(p);
  };
  add(1, 1);
  for (int i = 0; i <= 3; ++i)
    for (int j = 0; j <= 3; ++j)
      if (!(i == 1 && j == 1)) add(i, j);
  const int cut_copy = static_cast<int>(mo.points.size());  // (0,1) as seen from square (0,1)
  {
    medial::MedialPoint p = mo.points[id[{0, 1}]];
    mo.points.push_back(p);
  }
  medial::MedialSurface s;
  for (size_t p = 0; p < mo.points.size(); ++p) s.points.push_back(static_cast<int>(p));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      if (i == 1 && j == 1) continue;
      auto v = [&](int a, int b) {
        // Square (0,1) (above the cut edge (0,1)-(1,1)) uses the copy of (0,1).
        if (a == 0 && b == 1 && i == 0 && j == 1) return cut_copy;
        return id[{a, b}];
      };
      s.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      s.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }
  s.remeshed = true;
  mo.surfaces.push_back(s);
  frames::FrameSet fs;
  fs.frame_of_point.assign(mo.points.size(), -1);
  const auto f = crossfield::compute_surface_cross_field(mo, MedialSurfaceId(0), fs);
  ASSERT_EQ(f.failure, "");
  EXPECT_EQ(f.loops, 1);
  EXPECT_EQ(f.euler, 1);
  EXPECT_LT(f.index_defect, 1e-9);
  int fixed = 0;
  for (char c : f.fixed) fixed += c;
  EXPECT_EQ(fixed, 1);
}

// The harmonic cross field of a disc's mid-surface has one zero of order 4 at the centre (the
// boundary data are r^4 e^{4i phi}'s), which the mesh splits into four close singularities:
// blocks around a tiny central one. The diffusion steps move the four out, keeping their count
// and their signs.
TEST(CrossField, DiffusionStepsSpreadTheDiscsSingularities) {
  const auto& run = fields_run("builtin:disc");
  const auto& mo = run.medial.medial;
  // Mean distance from the disc's axis of the singular triangles, and their index sum.
  auto spread = [&](const crossfield::SurfaceCrossField& f, MedialSurfaceId sid, int& sum, int& count) {
    const auto& s = mo.surfaces[sid.index()];
    double total = 0;
    sum = count = 0;
    for (size_t t = 0; t < s.triangles.size(); ++t) {
      if (f.index[t] == 0) continue;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) c += mo.points[s.points[s.triangles[t][k]]].position / 3;
      total += std::hypot(c.x(), c.y());
      sum += f.index[t];
      ++count;
    }
    return count > 0 ? total / count : 0.0;
  };
  int mid = -1;
  for (size_t s = 0; s < run.crossfield.surfaces.size(); ++s) {
    int sum = 0, count = 0;
    spread(run.crossfield.surfaces[s], MedialSurfaceId(static_cast<int>(s)), sum, count);
    if (count == 4) mid = static_cast<int>(s);
  }
  ASSERT_GE(mid, 0) << "no surface with four singular triangles";
  crossfield::CrossFieldParams harmonic;
  harmonic.diffusion_steps = 0;
  const auto h = crossfield::compute_surface_cross_field(mo, MedialSurfaceId(mid), run.frames, harmonic);
  int sum_d = 0, count_d = 0, sum_h = 0, count_h = 0;
  const double r_d = spread(run.crossfield.surfaces[mid], MedialSurfaceId(mid), sum_d, count_d);
  const double r_h = spread(h, MedialSurfaceId(mid), sum_h, count_h);
  EXPECT_EQ(count_h, 4);
  EXPECT_EQ(sum_h, sum_d);
  EXPECT_EQ(sum_d, 4);  // four +1/4 points: Poincaré–Hopf on a disc aligned to its rim
  const double radius = 0.5 * run.medial.boundary.bbox.sizes().x();
  EXPECT_LT(r_h, 0.15 * radius);
  EXPECT_GT(r_d, 2 * r_h);
}
