// The sweep route on 2.5D parts (hexmesh/sweep_mesher.h): the caps' cells, one block per cell and
// level interval inside the solid, and a conformal hex mesh that keeps the solid's volume and
// boundary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/error.h"
#include "geometry/geometry.h"
#include "hexmesh/hex_mesh.h"
#include "hexmesh/sweep_mesher.h"
#include "test_support.h"

using namespace mhx;

namespace {

struct Swept {
  geometry::Solid solid;
  geometry::BoundaryModel boundary;
  std::optional<hexmesh::SweptSolid> result;
  std::string why_not;
};

Swept sweep(const std::string& input) {
  Swept s;
  s.solid = geometry::load_solid(input);
  s.boundary = geometry::build_boundary_model(s.solid, {});
  s.result = hexmesh::sweep_mesh(s.solid, s.boundary, {}, s.why_not);
  return s;
}

}  // namespace

// HexMe s07o, a unit cube with a quarter-round notch along part of one edge (x from 0.1 to
// 0.5): swept along x, its caps (x = −0.5, the notch's end at 0.1, x = 0.5) make two cells,
// the notch's quarter disc and the rest, and three blocks (the quarter disc only below 0.1).
TEST(Sweep, NotchedCubeIsThreePrismsAlongItsNotch) {
  const auto s = sweep(test::model_path("hexme/s07o_notch.step"));
  ASSERT_TRUE(s.result) << s.why_not;
  const auto& r = *s.result;
  EXPECT_NEAR(std::abs(r.axis.x()), 1.0, 1e-9);
  EXPECT_EQ(r.levels, 3);
  EXPECT_EQ(r.cells, 2);
  ASSERT_EQ(r.blocks.blocks.size(), 3u);
  const double pi = std::numbers::pi, quarter = pi * 0.25 / 4;
  std::vector<double> v;
  for (const auto& b : r.blocks.blocks) v.push_back(b.volume);
  std::sort(v.begin(), v.end());
  EXPECT_NEAR(v[0], quarter * 0.6, 0.02 * v[0]);        // the notch's quarter disc below 0.1
  EXPECT_NEAR(v[1], (1 - quarter) * 0.4, 0.02 * v[1]);  // the rest above it
  EXPECT_NEAR(v[2], (1 - quarter) * 0.6, 0.02 * v[2]);  // and below it
  // (its mesh is checked with the other models' below)
}

// The flip prism's twisted side is not along any direction, so it is not 2.5D; but its end
// triangles are affine images of each other joined by straight edges: one sweep, along z.
TEST(Sweep, FlipPrismIsOneSweepBetweenItsEnds) {
  const auto s = sweep("builtin:flip_prism");
  ASSERT_TRUE(s.result) << s.why_not;
  EXPECT_NEAR(std::abs(s.result->axis.z()), 1.0, 1e-3);  // from the ends' centres, which lean a little
  ASSERT_EQ(s.result->blocks.blocks.size(), 1u);
  EXPECT_EQ(s.result->blocks.blocks[0].kind, decompose::BlockKind::Swept);
}

// A tetrahedron is neither, and says both.
TEST(Sweep, TetrahedronIsNotSweptAndSaysWhy) {
  const auto s = sweep(test::model_path("hexme/s04o_tetrahedron.step"));
  EXPECT_FALSE(s.result);
  EXPECT_NE(s.why_not.find("neither along nor across"), std::string::npos) << s.why_not;
  EXPECT_NE(s.why_not.find("nor is it one sweep"), std::string::npos) << s.why_not;
}

// A plate with a centred boss: its caps make a cell under the boss and a ring around it with the
// same centre of mass. Each of Gmsh's surfaces goes to the cell holding its quads, so the two
// keep their own quads wherever the part lies (matched by nearest centre of mass, the tie went
// by the last digits: far from the origin both surfaces went to one cell, and 98 faces were
// non-conformal).
TEST(Sweep, CellsWithOneCentreKeepTheirOwnQuads) {
  for (const char* spec : {"builtin:disc_boss", "builtin:plate_boss"})
    for (const double far : {0.0, 1e4}) {
      // As the pipeline sees a user's file of it: written, read back and normalised.
      const geometry::Solid given = geometry::load_solid(spec);
      const auto path = test::temp_path(test::model_name(spec) + "_far.brep");
      geometry::write_brep(geometry::moved(given, Eigen::Vector3d::UnitZ(), 0,
                                           Eigen::Vector3d(1, -0.7, 0.4).normalized() * far *
                                               geometry::build_boundary_model(given, {}).diagonal),
                           path);
      Swept s;
      s.solid = geometry::normalised(geometry::load_solid(path.string()));
      std::filesystem::remove(path);
      s.boundary = geometry::build_boundary_model(s.solid, {});
      hexmesh::HexMeshParams params;
      params.size = s.boundary.equivalent_diagonal / 25;  // the default size
      s.result = hexmesh::sweep_mesh(s.solid, s.boundary, params, s.why_not);
      ASSERT_TRUE(s.result) << spec << ": " << s.why_not;
      EXPECT_EQ(s.result->cells, 2) << spec;
      geometry::ExactGeometry exact(s.solid, s.boundary);
      const auto q = hexmesh::assess_quality(
          s.result->mesh.mesh, [&](const geometry::Vec3& p) { return exact.distance_to_boundary_fast(p); },
          0.25 * s.result->mesh.size);
      EXPECT_EQ(q.inverted, 0) << spec << " moved by " << far;
      EXPECT_EQ(q.nonconformal_faces, 0) << spec << " moved by " << far;
    }
}

// Every 2.5D model (and the flip prism, one sweep) swept directly: blocks that are all swept
// or mappable prisms, whose volumes add up to the solid's, and a conformal all-hex mesh that
// keeps the volume and the boundary.
class SweepOnModel : public ::testing::TestWithParam<std::string> {};

TEST_P(SweepOnModel, PrismsAndAConformalFaithfulMesh) {
  const auto s = sweep(GetParam());
  ASSERT_TRUE(s.result) << s.why_not;
  const auto& r = *s.result;
  EXPECT_EQ(r.blocks.count(decompose::BlockKind::Other), 0);
  EXPECT_LT(r.blocks.volume_error, 0.01);
  std::vector<int> per_block(r.blocks.blocks.size(), 0);
  for (auto id : r.mesh.mesh.block) ++per_block.at(id.index());
  for (size_t i = 0; i < per_block.size(); ++i) EXPECT_GT(per_block[i], 0) << "block " << i;
  geometry::ExactGeometry exact(s.solid, s.boundary);
  const auto q = hexmesh::assess_quality(
      r.mesh.mesh, [&](const geometry::Vec3& p) { return exact.distance_to_boundary_fast(p); }, 0.25 * r.mesh.size);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_EQ(q.nonconformal_faces, 0);
  EXPECT_LE(std::abs(q.volume - s.boundary.volume) / s.boundary.volume, 0.005);
  EXPECT_LE(q.max_boundary_distance / s.boundary.diagonal, 1e-3);
  EXPECT_NEAR(q.boundary_area, s.boundary.area, 0.01 * s.boundary.area);
  EXPECT_GE(q.min_scaled_jacobian, 0.3);
}

INSTANTIATE_TEST_SUITE_P(Models, SweepOnModel,
                         ::testing::Values(test::model_path("hexme/s01o_cube.step"),
                                           test::model_path("hexme/s07o_notch.step"),
                                           test::model_path("hexme/s09o_bridge.step"),
                                           test::model_path("hexme/s11o_cube_cyl.step"),
                                           test::model_path("hexme/s15o_cylinder.step"), "builtin:block_hole",
                                           "builtin:plate_holes", "builtin:l_bracket", "builtin:plate_boss",
                                           "builtin:disc", "builtin:long_prism:n=5", "builtin:flip_prism"),
                         [](const auto& info) { return test::model_name(info.param); });
