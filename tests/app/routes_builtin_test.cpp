// Stage 7 on the paper's cases (built-in models): mapped blocks by the medial route at the paper's
// quality, and the flip prism as one swept block.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <set>

#include "app/routes.h"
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

// The flip prism: its partition surfaces close (the cut where its Type-1 line leaves the axis
// included), so the medial route splits it, but into regions that are not blocks: around its
// positive line, the sheets of the two corners under 45° are partition surfaces (5 in all),
// and the regions between them and the faces have a triangular section. Uncut, it is one swept block
// between its end triangles (a twisted one), which the structured mesher meshes better than
// the sweep route does.
TEST(HexMeshSweepRoute, FlipPrismIsOneSweptBlockAfterTheMedialRouteFails) {
  const auto& run = pipeline_run("builtin:flip_prism");
  ASSERT_FALSE(run.failure) << run.failure->what();
  const auto& r = run.report;
  EXPECT_EQ(r.at("route"), "medial, then one block");
  EXPECT_NE(r.at("one_block").at("because").get<std::string>().find("is not a block"), std::string::npos);
  EXPECT_EQ(r.at("one_block").at("kind"), "swept");
  EXPECT_EQ(r.at("sweep").at("why_not"), "the solid as one block meshes better");
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Swept), 1);
  // Against the sweep route's own mesh of it.
  std::string why;
  const auto swept = hexmesh::sweep_mesh(run.solid, run.boundary,
                                         hexmesh::HexMeshParams{}, why, {});
  ASSERT_TRUE(swept.has_value()) << why;
  geometry::ExactGeometry exact(run.solid, run.boundary);
  const auto qs = hexmesh::assess_quality(
      swept->mesh.mesh, [&](const geometry::Vec3& p) { return exact.distance_to_boundary_fast(p); }, 0.25 * swept->mesh.size);
  EXPECT_GE(run.quality.min_scaled_jacobian, qs.min_scaled_jacobian - 0.01);
  EXPECT_GT(run.quality.avg_scaled_jacobian, qs.avg_scaled_jacobian);
}

// A split that fails outright (here: no fuzzy value to try, as when the splitter fails at each)
// fails its route only: the L-bracket's medial and one-block routes fail with that reason, and
// the sweep route, which uses no splitter, meshes it.
TEST(HexMeshSweepRoute, SplitterFailureFallsBackToTheNextRoute) {
  app::Options options;
  options.decompose.fuzzy.clear();
  const app::Run run = app::run_pipeline(geometry::load_solid("builtin:l_bracket"), options, Context());
  ASSERT_FALSE(run.failure) << run.failure->what();
  EXPECT_EQ(run.report.at("route"), "medial, then sweep");
  ASSERT_FALSE(run.routes.empty());
  EXPECT_EQ(run.routes.front().outcome, app::RouteOutcome::Failed);
  EXPECT_NE(run.routes.front().reason.find("the splitter failed"), std::string::npos) << run.routes.front().reason;
  EXPECT_EQ(run.quality.inverted, 0);
}

// A route's mesh with an inverted hex is no mesh: the route fails with the reason the checks
// give (naming the hex's block), its mesh is kept aside, and the next route is tried; a mesh
// without one is left as it is.
TEST(Stage7Routes, AMeshWithAnInvertedHexIsTheRoutesFailure) {
  auto two_hexes = [](bool invert_second) {
    app::RouteResult r;
    r.outcome = app::RouteOutcome::Meshed;
    r.mesh.emplace();
    hexmesh::HexMesh& m = r.mesh->mesh.mesh;
    for (int k = 0; k < 12; ++k) m.nodes.emplace_back(k % 2, (k / 2) % 2, k / 4);  // a column of two cubes
    m.hexes = {{0, 1, 3, 2, 4, 5, 7, 6}, {4, 5, 7, 6, 8, 9, 11, 10}};
    if (invert_second) std::swap(m.hexes[1][1], m.hexes[1][3]);  // the same corners, turned inside out
    m.block = {BlockId(0), BlockId(3)};
    r.mesh->quality = hexmesh::assess_quality(m, [](const geometry::Vec3&) { return 0.0; }, 0.1);
    return r;
  };
  app::RouteResult good = two_hexes(false);
  ASSERT_EQ(good.mesh->quality.inverted, 0);
  app::reject_invalid_mesh(good);
  EXPECT_EQ(good.outcome, app::RouteOutcome::Meshed);
  EXPECT_TRUE(good.mesh.has_value());
  EXPECT_TRUE(good.reason.empty());

  app::RouteResult bad = two_hexes(true);
  ASSERT_EQ(bad.mesh->quality.inverted, 1);
  app::reject_invalid_mesh(bad);
  EXPECT_EQ(bad.outcome, app::RouteOutcome::Failed);
  EXPECT_FALSE(bad.mesh.has_value());
  ASSERT_TRUE(bad.rejected.has_value());
  EXPECT_EQ(bad.rejected->mesh.mesh.hexes.size(), 2u);
  ASSERT_TRUE(bad.error.has_value());
  EXPECT_EQ(bad.error->stage, "hexmesh");
  EXPECT_EQ(bad.reason, "hexmesh: 1 inverted hexes (blocks 3) and " +
                            std::to_string(bad.rejected->quality.nonconformal_faces) + " non-conformal faces");
}

// Paper Fig. 15: the half-disc's two negative singularities and their separatrices cut it into
// four quadrilateral blocks, each one layer of hexes through the thickness at the default size.
TEST(HexMeshPaperCases, HalfDiscIsFourMappedBlocks) {
  const auto& run = pipeline_run("builtin:half_disc");
  ASSERT_FALSE(run.failure) << run.failure->what();
  EXPECT_EQ(run.blocks.blocks.size(), 4u);
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Mappable), 4);
  EXPECT_GE(run.quality.avg_scaled_jacobian, 0.94);
}

// Paper Figs. 27–29: the round plate with two holes has six positive and two negative
// singularities. Streamlines that meet across go through each other (the network's T-junctions
// would leave block faces that a neighbour only partly covers), so every region is a mapped
// block; the paper's hand-made blocks gave 0.68 / 0.97.
TEST(HexMeshPaperCases, PlateWithHolesIsMappedBlocksAtThePapersQuality) {
  const auto& run = pipeline_run("builtin:plate_holes");
  ASSERT_FALSE(run.failure) << run.failure->what();
  const auto& sing = run.singularities;
  EXPECT_EQ(sing.positive, 6);
  EXPECT_EQ(sing.negative, 2);
  EXPECT_FALSE(run.network.crossings.empty());
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Mappable), static_cast<int>(run.blocks.blocks.size()));
  EXPECT_GE(run.quality.min_scaled_jacobian, 0.68);
  EXPECT_GE(run.quality.avg_scaled_jacobian, 0.94);
}

// The disc's four negative singularities: the separatrices between neighbouring ones (each
// traced once, captured by the point it heads for) close a central block, and one separatrix
// from each runs to the rim: five blocks, none a lens between two copies of one separatrix.
TEST(HexMeshPaperCases, DiscIsACentralBlockAndFourAround) {
  const auto& run = pipeline_run("builtin:disc");
  ASSERT_FALSE(run.failure) << run.failure->what();
  EXPECT_EQ(run.singularities.lines.size(), 4u);
  EXPECT_EQ(run.blocks.blocks.size(), 5u);
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Mappable), 5);
  std::vector<double> v;
  for (const auto& b : run.blocks.blocks) v.push_back(b.volume);
  std::sort(v.begin(), v.end());
  // The central block is the smallest, but no sliver: the harmonic cross field put the four
  // singularities at a tenth of the radius (a central block of 1/40 of the others, hexes of
  // 0.44); the diffusion steps move them out. The four around it are alike (the disc's
  // symmetry, up to the sampling).
  EXPECT_GT(v[0], 0.1 * v[1]);
  EXPECT_LT(v[4], 1.1 * v[1]);
  EXPECT_GE(run.quality.min_scaled_jacobian, 0.68);
}

// The plate with a round boss by the medial route alone (paper Figs. 30–34 in small): the
// diagonals from the plate's four positive points cross the square of the boss's four negative
// points, the concave circle's plane and cylinder cut the solid at the boss's foot, and every
// region is a mapped block; the mesh is conformal across the boss's foot (the blocks under the
// boss end where the boss's own do) and keeps the solid's volume.
TEST(HexMeshPaperCases, RoundBossIsMappedBlocksByTheMedialRoute) {
  const auto& run = pipeline_run("builtin:plate_cyl_boss", false);
  ASSERT_FALSE(run.failure) << run.failure->what();
  ASSERT_TRUE(run.mesh.has_value());
  const auto& d = run.blocks;
  EXPECT_EQ(d.count(decompose::BlockKind::Mappable), static_cast<int>(d.blocks.size()));
  EXPECT_EQ(d.invalid_blocks, 0);
  EXPECT_EQ(d.internal_faces, 0);
  EXPECT_EQ(run.quality.inverted, 0);
  EXPECT_EQ(run.quality.nonconformal_faces, 0);
  const auto& b = run.boundary;
  EXPECT_LE(std::abs(run.quality.volume - b.volume) / b.volume, 0.005);
  EXPECT_GE(run.quality.min_scaled_jacobian, 0.6);
  EXPECT_GE(run.quality.avg_scaled_jacobian, 0.94);
}
