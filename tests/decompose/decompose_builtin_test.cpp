// Cutting built-in models into blocks: corner cuts, the O-grid around holes, concave cuts, and cut
// faces left inside a region named by their partition surfaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <set>

#include "core/error.h"
#include "decompose/corner_cuts.h"
#include "geometry/geometry.h"
#include "geometry/ruled_faces.h"
#include "hexmesh/block_mesher.h"
#include "hexmesh/sweep_mesher.h"
#include "pipeline_cache.h"
#include "test_support.h"

using namespace mhx;
using test::pipeline_run;

namespace {

/// Checks that `run` cut `hole_cuts` O-grid faces and made `blocks` blocks, all mapped; their
/// volumes, sorted.
std::vector<double> mapped_o_grid_volumes(const app::Run& run, int hole_cuts, int blocks) {
  EXPECT_EQ(run.blocks.hole_cuts, hole_cuts);
  EXPECT_EQ(static_cast<int>(run.blocks.blocks.size()), blocks);
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Mappable), blocks);
  std::vector<double> v;
  for (const auto& b : run.blocks.blocks) v.push_back(b.volume);
  std::sort(v.begin(), v.end());
  return v;
}

/// The built-in box, its boundary model, and its bounding box grown by 1 each way (cut faces
/// reach past the solid).
struct BoxWithMargin {
  geometry::Solid solid = geometry::load_solid("builtin:box");
  geometry::BoundaryModel boundary = geometry::build_boundary_model(solid);
  Eigen::Vector3d lo = boundary.bbox.min() - Eigen::Vector3d::Constant(1);
  Eigen::Vector3d hi = boundary.bbox.max() + Eigen::Vector3d::Constant(1);

  /// A vertical cut from (p.x, p.y) to (q.x, q.y), through the whole height and past it.
  geometry::RuledStrip strip(const Eigen::Vector2d& p, const Eigen::Vector2d& q, int id) const {
    using V = Eigen::Vector3d;
    return {{V(p.x(), p.y(), hi.z()), V(q.x(), q.y(), hi.z())}, {V(p.x(), p.y(), lo.z()), V(q.x(), q.y(), lo.z())}, id};
  }
};

}  // namespace

// The corner split on a box is its eight octants; solids it does not apply to say why.
TEST(CornerCuts, BoxIsEightOctantsAndOthersSayWhyNot) {
  const auto solid = geometry::load_solid("builtin:box");
  const auto boundary = geometry::build_boundary_model(solid);
  std::string why;
  const auto cuts = decompose::corner_cuts(boundary, why);
  ASSERT_TRUE(cuts) << why;
  EXPECT_EQ(cuts->size(), 12u);
  EXPECT_EQ(cuts->planar(), 12);  // each on a plane of symmetry
  const auto d = decompose::decompose_solid(solid, boundary, *cuts, {});
  EXPECT_TRUE(d.problem.empty()) << d.problem;
  ASSERT_EQ(d.blocks.size(), 8u);
  for (const auto& b : d.blocks) {
    EXPECT_EQ(b.kind, decompose::BlockKind::Mappable);
    EXPECT_NEAR(b.volume, boundary.volume / 8, 2e-3 * boundary.volume);
  }
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"builtin:l_bracket", "is not a convex edge"},
      {"builtin:plate_holes", "is not a planar polygon without holes"},
      {"builtin:half_disc", "is not a planar polygon without holes"}};
  for (const auto& [spec, reason] : refused) {
    std::string why_not;
    EXPECT_FALSE(decompose::corner_cuts(geometry::build_boundary_model(geometry::load_solid(spec)), why_not)) << spec;
    EXPECT_NE(why_not.find(reason), std::string::npos) << spec << ": " << why_not;
  }
}

// The block with a through hole has no singularity, so no partition surface reaches the hole:
// a ring O-grid around it (a plane parallel to each side, half-planes from the axis to the
// ring's corners) makes four ring blocks with 45° corners and eight boxes around them, and
// meets the paper's bar for this part (0.69 / 0.94).
TEST(HexMeshHoleCuts, BlockWithHoleIsARingOGrid) {
  const auto& run = pipeline_run("builtin:block_hole");
  ASSERT_FALSE(run.failure) << run.failure->what();
  // The hole is centred: the four ring blocks are congruent, and so are the four corner boxes
  // (to the few 1e-3 their triangulations' volumes differ by).
  const std::vector<double> v = mapped_o_grid_volumes(run, 8, 12);
  int fours = 0;
  for (size_t i = 0; i + 3 < v.size(); ++i)
    if (std::abs(v[i + 3] - v[i]) < 3e-3 * v[i] && (i == 0 || std::abs(v[i - 1] - v[i]) > 3e-3 * v[i])) ++fours;
  EXPECT_EQ(fours, 2) << "two sets of four equal blocks: the ring and the corners";
  EXPECT_GE(run.quality.min_scaled_jacobian, 0.68);
  EXPECT_GE(run.quality.avg_scaled_jacobian, 0.94);
}

// The same block with every face, edge and curve stored as a B-spline (BRepBuilderAPI_NurbsConvert,
// written and read back as BREP, as some exporters give parts): its planes and cylinder are
// recognised, its sides are straight though not lines, and it gets the same ring O-grid and mesh.
TEST(HexMeshHoleCuts, BlockWithHoleStoredAsBSplinesIsTheSameRingOGrid) {
  const auto& given = pipeline_run("builtin:block_hole");
  ASSERT_FALSE(given.failure) << given.failure->what();
  geometry::Transform bsplines;
  bsplines.bsplines = true;
  const std::filesystem::path path = test::temp_path("block_hole_bsplines.brep");
  geometry::write_brep(geometry::transformed(geometry::load_solid("builtin:block_hole"), bsplines), path);
  const app::Run run = app::run_pipeline(path.string(), app::Options(), Context());
  std::filesystem::remove(path);
  ASSERT_FALSE(run.failure) << run.failure->what();
  EXPECT_EQ(run.report.at("boundary").at("recognised_faces").at("cylinders"), 1);
  EXPECT_EQ(run.report.at("boundary").at("recognised_faces").at("planes"), 6);
  mapped_o_grid_volumes(run, 8, 12);
  ASSERT_TRUE(run.mesh && given.mesh);
  EXPECT_EQ(run.mesh->mesh.hexes.size(), given.mesh->mesh.hexes.size());
  EXPECT_NEAR(run.quality.min_scaled_jacobian, given.quality.min_scaled_jacobian, 0.01);
}

// A round plate with one centred hole has no singularity and no corner to cut towards: four
// half-planes at right angles from the hole's axis (made once, though both caps see the
// hole) make four ring sectors, meshed with no hex worse than 0.9.
TEST(HexMeshHoleCuts, RoundPlateWithOneHoleIsFourRingSectors) {
  const auto& run = pipeline_run("builtin:plate_holes:holes=1");
  ASSERT_FALSE(run.failure) << run.failure->what();
  const std::vector<double> v = mapped_o_grid_volumes(run, 4, 4);
  ASSERT_FALSE(v.empty());
  EXPECT_LT(v.back() - v.front(), 3e-3 * v.back()) << "four congruent sectors";
  EXPECT_GE(run.quality.min_scaled_jacobian, 0.9);
}

// Cuts at concave edges: the L-bracket is three boxes, the plate with a boss ten (nine plate
// pieces under the boss's side planes, and the boss), all with unit scaled Jacobian.
TEST(HexMeshConcaveCuts, LBracketAndBossAreBoxes) {
  const auto& l = pipeline_run("builtin:l_bracket");
  ASSERT_FALSE(l.failure) << l.failure->what();
  EXPECT_EQ(l.blocks.blocks.size(), 3u);
  EXPECT_NEAR(l.quality.min_scaled_jacobian, 1.0, 1e-9);
  const auto& p = pipeline_run("builtin:plate_boss");
  ASSERT_FALSE(p.failure) << p.failure->what();
  EXPECT_EQ(p.blocks.blocks.size(), 10u);
  EXPECT_NEAR(p.quality.min_scaled_jacobian, 1.0, 1e-9);
}

// Where cut faces are left inside a region (a cut that does not go through), the
// decomposition names the cuts (partition surfaces) they come from: a box cut through by one
// plane (id 0) and half-way into one of its halves by another (id 1).
TEST(Decompose, FacesLeftInsideARegionNameTheirPartitionSurfaces) {
  using V = Eigen::Vector2d;
  const BoxWithMargin box;
  const auto& [solid, boundary, lo, hi] = box;
  const auto& bb = boundary.bbox;
  const double x = bb.center().x(), y = bb.center().y();
  const double stop = bb.min().x() + 0.25 * bb.sizes().x();  // inside the half x < centre
  const auto faces = geometry::make_ruled_faces({box.strip(V(x, lo.y()), V(x, hi.y()), 0),      // through
                                                 box.strip(V(lo.x(), y), V(stop, y), 1)},  // part-way
                                                nullptr, 1e-3 * boundary.diagonal);
  ASSERT_EQ(faces.size(), 2u);
  decompose::DecomposeParams params;
  params.cut_concave = params.cut_holes = false;
  const auto d = decompose::decompose_solid(solid, boundary, faces, params);
  EXPECT_EQ(d.blocks.size(), 2u) << "the part-way cut splits nothing; " << d.problem;
  EXPECT_GT(d.internal_faces, 0);
  EXPECT_EQ(d.internal_surfaces, std::vector<int>{1});
  EXPECT_LT(d.volume_error, 1e-6);
}

// Two cuts that nearly meet: a box cut into quadrants by four half-planes from its axis, the
// western one shifted by 5e-4 of the diagonal, between the two fuzzy values. Split at the
// tighter value only, the cuts stay apart: the quadrants are cubes, but the western ones' sides
// towards x = centre end at the shifted line and the eastern ones' at the axis, so their
// meshes could not meet node to node; the split says so. At the looser value the ends merge
// and the four cubes match side for side.
TEST(Decompose, CutsThatNearlyMeetGiveMatchingCubesOnlyWhenMerged) {
  using V = Eigen::Vector2d;
  const BoxWithMargin box;
  const auto& [solid, boundary, lo, hi] = box;
  const auto& bb = boundary.bbox;
  const double x = bb.center().x(), y = bb.center().y(), shift = 5e-4 * boundary.diagonal;
  const auto faces = geometry::make_ruled_faces({box.strip(V(x, y), V(x, hi.y()), 0),                     // north
                                                 box.strip(V(x, y), V(hi.x(), y), 1),                     // east
                                                 box.strip(V(x, lo.y()), V(x, y), 2),                     // south
                                                 box.strip(V(lo.x(), y + shift), V(x, y + shift), 3)},  // west
                                                nullptr, 1e-3 * boundary.diagonal);
  ASSERT_EQ(faces.size(), 4u);
  decompose::DecomposeParams params;
  params.cut_concave = params.cut_holes = false;
  params.fuzzy = {1e-4};
  const auto tight = decompose::decompose_solid(solid, boundary, faces, params);
  ASSERT_EQ(tight.blocks.size(), 4u);
  for (const auto& b : tight.blocks) EXPECT_EQ(b.kind, decompose::BlockKind::Mappable);
  EXPECT_NE(tight.problem.find("different corners"), std::string::npos) << tight.problem;
  params.fuzzy = {1e-4, 1e-3};
  const auto loose = decompose::decompose_solid(solid, boundary, faces, params);
  EXPECT_TRUE(loose.problem.empty()) << loose.problem;
  EXPECT_NEAR(loose.fuzzy, 1e-3 * boundary.diagonal, 1e-12 * boundary.diagonal);
  ASSERT_EQ(loose.blocks.size(), 4u);
  for (const auto& b : loose.blocks) EXPECT_EQ(b.kind, decompose::BlockKind::Mappable);
  EXPECT_LT(loose.volume_error, 1e-6);
}
