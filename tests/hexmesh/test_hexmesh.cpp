// Stage 7 on whole models: the block decomposition and the hex mesh meet the bars
// (all hex, none inverted, conformal, volume and boundary kept, quality), the paper's half-disc
// splits into its four quadrilateral blocks, both meshers agree, and Gmsh reads mesh.msh back.
#include <gtest/gtest.h>
#include <gmsh.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <set>

#include "core/error.h"
#include "hexmesh/sweep_mesher.h"
#include "decompose/corner_cuts.h"
#include "geometry/ruled_faces.h"
#include "hexmesh/block_mesher.h"
#include "geometry/geometry.h"
#include "test_support.h"

using namespace mhx;

namespace {

/// The whole pipeline on `input` (cached); `fallbacks` false: the medial route alone.
const app::PipelineRun& pipeline_run(const std::string& input, bool fallbacks = true) {
  static std::map<std::pair<std::string, bool>, std::unique_ptr<app::PipelineRun>> cache;
  auto it = cache.find({input, fallbacks});
  if (it == cache.end()) {
    app::RunOptions opt;
    opt.network.fields.medial.check_stride = 50;
    opt.sweep_fallback = opt.corner_fallback = fallbacks;
    it = cache.emplace(std::make_pair(input, fallbacks),
                       std::make_unique<app::PipelineRun>(app::run_pipeline(input, opt, {})))
             .first;
  }
  return *it->second;
}

struct Case {
  std::string input;
  double min_sj;  ///< the bar: 0.68 on the paper's kinds of parts, 0.3 elsewhere
  double avg_sj;  ///< and an average of 0.94 on the paper's kinds
};

std::vector<Case> meshed_cases() {
  return {{"builtin:box", 0.68, 0.94},
          {"builtin:l_bracket", 0.3, 0},
          {"builtin:plate_boss", 0.68, 0.94},
          {"builtin:long_prism", 0.68, 0.94},
          {"builtin:short_prism", 0.68, 0.94},
          {"builtin:long_prism:n=5", 0.68, 0.94},
          {"builtin:short_prism:n=5", 0.68, 0.94},
          {"builtin:half_disc", 0.68, 0.94},
          {"builtin:disc", 0.3, 0},
          {"builtin:block_hole", 0.68, 0.94},
          {"builtin:plate_holes", 0.68, 0.94},
          {"builtin:plate_holes:holes=1", 0.68, 0.94},
          {"builtin:flip_prism", 0.3, 0},
          {"builtin:disc_boss", 0.68, 0.94},
          {"builtin:plate_cyl_boss", 0.3, 0},
          {test::model_path("hexme/s01o_cube.step"), 0.3, 0},
          {test::model_path("hexme/s02o_prism.step"), 0.3, 0},
          {test::model_path("hexme/s03o_pentagon.step"), 0.3, 0},
          {test::model_path("hexme/s04o_tetrahedron.step"), 0.3, 0},
          {test::model_path("hexme/s06o_dodecahedron.step"), 0.3, 0},
          {test::model_path("hexme/s07o_notch.step"), 0.3, 0},
          {test::model_path("hexme/s11o_cube_cyl.step"), 0.3, 0},
          {test::model_path("hexme/s15o_cylinder.step"), 0.3, 0},
          {test::model_path("extra/box_boss_offcentre.brep"), 0.3, 0},
          {test::model_path("extra/stepped_shaft.brep"), 0.3, 0}};
}

}  // namespace

class HexMeshOnModel : public ::testing::TestWithParam<Case> {};

TEST_P(HexMeshOnModel, AllHexConformalAndFaithful) {
  const auto& c = GetParam();
  const auto& run = pipeline_run(c.input);
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  ASSERT_TRUE(run.mesh.has_value());
  const auto& d = run.blocks;
  EXPECT_EQ(d.count(decompose::BlockKind::Other), 0);
  EXPECT_EQ(d.invalid_blocks, 0);
  if (d.internal_faces == 0) {
    EXPECT_TRUE(d.internal_surfaces.empty());
  }
  EXPECT_LT(d.volume_error, decompose::DecomposeParams{}.volume_tolerance)
      << "the blocks' volumes (of their triangulations) add up to the solid's";
  const auto& q = run.quality;
  const auto& m = run.mesh->mesh;
  EXPECT_GT(m.hexes.size(), 0u);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_EQ(q.nonconformal_faces, 0);
  const auto& b = run.network.fields.medial.boundary;
  EXPECT_LE(std::abs(q.volume - b.volume) / b.volume, 0.005);
  EXPECT_LE(q.max_boundary_distance / b.diagonal, 1e-3);
  EXPECT_GE(q.min_scaled_jacobian, c.min_sj);
  EXPECT_GE(q.avg_scaled_jacobian, c.avg_sj);
  // Smoothing never made the worst hex worse (the report's figures are after it).
  EXPECT_GE(run.mesh->smoothing.min_after, run.mesh->smoothing.min_before);
  EXPECT_NEAR(run.mesh->smoothing.min_after, q.min_scaled_jacobian, 1e-12);
  EXPECT_LE(q.min_scaled_jacobian, q.avg_scaled_jacobian + 1e-12);
  // Every block holds hexes, and every hex belongs to a block.
  std::vector<int> per_block(d.blocks.size(), 0);
  for (auto id : m.block) {
    ASSERT_TRUE(id.valid() && id.index() < d.blocks.size());
    ++per_block[id.index()];
  }
  for (size_t i = 0; i < per_block.size(); ++i) EXPECT_GT(per_block[i], 0) << "block " << i;
  // The boundary quads cover the solid's boundary area (to the faceting of curved faces).
  EXPECT_NEAR(q.boundary_area, b.area, 0.01 * b.area);
}

INSTANTIATE_TEST_SUITE_P(Run, HexMeshOnModel, ::testing::ValuesIn(meshed_cases()),
                         [](const auto& info) {
                           const auto& in = info.param.input;
                           std::string n = in.rfind("builtin:", 0) == 0 ? in.substr(8)
                                                                        : std::filesystem::path(in).stem().string();
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// The models the medial route cannot do yet, each with the stage and reason it stops at: the
// pipeline ends with that message, not with a wrong mesh. A ratchet: when one of them starts to
// work, move it to the list above.
TEST(HexMeshKnownGaps, ModelsNotDecomposedYetSayWhy) {
  const std::vector<std::pair<std::string, std::string>> gaps = {
      {test::model_path("hexme/s04o_tetrahedron.step"), "decompose: region 0 is not a block"},
      // No partition surface since its three singular points on sheet borders were dropped
      // (they crossed each other): the cut along the dome's concave circle leaves the cube with
      // a hole in its top face and the dome, neither a block.
      {test::model_path("hexme/s05o_cube_sphere.step"), "decompose: region 0 is not a block"},
      // Its partition surfaces close with no crossing since session 16, but they come from two
      // positive Type-2 points on two of the three sheets its 3-fold symmetry makes alike (noise
      // of the field next to the cluster of medial vertices at the cube's centre): of the 6
      // regions none is a block.
      {test::model_path("hexme/s14o_cube_corner_sub_sphere.step"), "decompose: region 0 is not a block"}};
  for (const auto& [input, why] : gaps) {
    const auto& run = pipeline_run(input, false);
    EXPECT_EQ(run.failure.rfind(why, 0), 0u) << input << ": " << run.failure;
    if (run.mesh) {  // a mesh kept to be looked at must be one the checks reject
      EXPECT_GT(run.quality.inverted + run.quality.nonconformal_faces, 0) << input;
    }
  }
}

// Where cut faces are left inside a region (a cut that does not go through), the
// decomposition names the cuts (partition surfaces) they come from: a box cut through by one
// plane (id 0) and half-way into one of its halves by another (id 1).
TEST(HexMeshKnownGaps, FacesLeftInsideARegionNameTheirPartitionSurfaces) {
  using V = Eigen::Vector3d;
  const auto solid = geometry::load_solid("builtin:box");
  const auto boundary = geometry::build_boundary_model(solid);
  const auto& bb = boundary.bbox;
  const V lo = bb.min() - V::Constant(1), hi = bb.max() + V::Constant(1);
  const double x = bb.center().x(), y = bb.center().y();
  const geometry::RuledStrip through{{V(x, lo.y(), hi.z()), V(x, hi.y(), hi.z())},
                                     {V(x, lo.y(), lo.z()), V(x, hi.y(), lo.z())}, 0};
  const double stop = bb.min().x() + 0.25 * bb.sizes().x();  // inside the half x < centre
  const geometry::RuledStrip partway{{V(lo.x(), y, hi.z()), V(stop, y, hi.z())},
                                     {V(lo.x(), y, lo.z()), V(stop, y, lo.z())}, 1};
  const auto faces = geometry::make_ruled_faces({through, partway}, nullptr, 1e-3 * boundary.diagonal);
  ASSERT_EQ(faces.size(), 2u);
  decompose::DecomposeParams params;
  params.cut_concave = params.cut_holes = false;
  const auto d = decompose::decompose_solid(solid, boundary, faces, params);
  EXPECT_EQ(d.blocks.size(), 2u) << "the part-way cut splits nothing; " << d.problem;
  EXPECT_GT(d.internal_faces, 0);
  EXPECT_EQ(d.internal_surfaces, std::vector<int>{1});
  EXPECT_LT(d.volume_error, 1e-6);
}

// A medial object degenerate at something other than a cylinder (HexMe s17o, a sphere: every
// ball touches it along a circle or at its centre along the whole sphere) stops at stage 2,
// naming the face and the kind of surface, before any block is made.
TEST(HexMeshKnownGaps, DegenerateMedialObjectOtherThanACylinderStopsAtStageTwo) {
  app::RunOptions opt;
  opt.network.fields.medial.check_stride = 50;
  try {
    app::run_pipeline(test::model_path("hexme/s17o_sphere.step"), opt, {});
    ADD_FAILURE() << "s17o went through stage 2";
  } catch (const StageError& e) {
    EXPECT_EQ(e.stage, "medial");
    EXPECT_NE(std::string(e.what()).find("degenerate medial object at face 0, a sphere"), std::string::npos)
        << e.what();
  }
}

namespace {

// The block volumes of `run`, sorted, against `expected` (sorted here), each to `rel`. The
// blocks' volumes are of their triangulations, made to 2e-3 of the diagonal: a block on a
// cylinder of radius r comes out short by about that over r (1.2 % on s11o's boss).
void expect_block_volumes(const app::PipelineRun& run, std::vector<double> expected, double rel) {
  std::vector<double> got;
  for (const auto& b : run.blocks.blocks) got.push_back(b.volume);
  std::sort(got.begin(), got.end());
  std::sort(expected.begin(), expected.end());
  ASSERT_EQ(got.size(), expected.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], rel * expected[i]) << "block " << i;
}

}  // namespace

// HexMe s11o, a 15³ cube with a boss of radius 5 and height 10 on the middle of its top: the
// boss's axis is a degenerate medial object, so the pipeline skips the direction fields and
// cuts an O-grid around it. The blocks are then known: the inner column (a square of half the
// radius' half-width, so side 5) in the boss and in the cube, four ring sectors in each, and
// four pieces between the extended cylinder and the cube's sides, split at its vertical edges.
TEST(HexMeshAxisOGrid, CubeWithBossIsFourteenBlocksOfKnownVolumes) {
  const auto& run = pipeline_run(test::model_path("hexme/s11o_cube_cyl.step"));
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  EXPECT_FALSE(run.medial_route);
  EXPECT_TRUE(run.network.network.streamlines.empty()) << "stages 3-6 did not run";
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Mappable), 14);
  const double pi = std::numbers::pi, r = 5, side = 5, boss = 10, cube = 15;
  const double ring = (pi * r * r - side * side) / 4, outer = (cube * cube - pi * r * r) / 4;
  expect_block_volumes(run, {side * side * boss, side * side * cube, ring * boss, ring * boss, ring * boss,
                             ring * boss, ring * cube, ring * cube, ring * cube, ring * cube, outer * cube,
                             outer * cube, outer * cube, outer * cube},
                       0.02);
}

// A stepped shaft (radius 5 then 3 on one axis): one column and one set of half-planes for
// both cylinders, sized by the smaller, so that every block is mappable: the column and four
// ring sectors in the thin part, the column and two rings of four in the thick one.
TEST(HexMeshAxisOGrid, SteppedShaftSharesOneColumn) {
  const auto& run = pipeline_run(test::model_path("extra/stepped_shaft.brep"));
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  EXPECT_FALSE(run.medial_route);
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Mappable), 14);
  const double pi = std::numbers::pi, side = 3;  // the column's side: half the smaller radius, twice
  const double inner = (pi * 9 - side * side) / 4, outer = pi * (25 - 9) / 4;
  expect_block_volumes(run, {side * side * 8, side * side * 10, inner * 8, inner * 8, inner * 8, inner * 8,
                             inner * 10, inner * 10, inner * 10, inner * 10, outer * 10, outer * 10, outer * 10,
                             outer * 10},
                       0.02);
}

// HexMe s15o, a cylinder of radius 10 and length 30: the classic five-block O-grid.
TEST(HexMeshAxisOGrid, CylinderIsTheFiveBlockOGrid) {
  const auto& run = pipeline_run(test::model_path("hexme/s15o_cylinder.step"));
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  EXPECT_FALSE(run.medial_route);
  const double pi = std::numbers::pi, r = 10, side = 10, h = 30;
  const double ring = (pi * r * r - side * side) / 4 * h;
  expect_block_volumes(run, {side * side * h, ring, ring, ring, ring}, 0.02);
}

// HexMe s07o (a cube with a quarter-round notch along part of an edge): a 2.5D part whose
// sections need no singular point. The singular triangles of its cross fields are all in
// surface corners at medial vertices (dropped as such), so the medial route has no partition
// surface and cuts at the concave edges only; one of the blocks it gets is swept from a cut face
// it shares with another, which the structured mesher does not take. The sweep route meshes
// the cube, and the report keeps why the first route failed.
TEST(HexMeshSweepRoute, NotchedCubeIsSweptAfterTheMedialRouteFails) {
  const auto& run = pipeline_run(test::model_path("hexme/s07o_notch.step"));
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  const auto& r = run.network.fields.medial.report;
  EXPECT_EQ(r.at("route"), "medial, then sweep");
  EXPECT_EQ(r.at("sweep").at("because").get<std::string>().rfind("hexmesh: ", 0), 0u) << r.at("sweep").at("because");
  EXPECT_EQ(r.at("singularities").at("type2"), 0);
  EXPECT_GT(r.at("singularities").at("corner_points").get<int>(), 0);
  EXPECT_EQ(r.at("partition").at("surfaces"), 0);
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Swept), 3);
  EXPECT_EQ(r.at("blocks").at("swept"), 3);
}

// HexMe s09o (a block with an arch): its sections need no singular point, so the medial route
// leaves it one swept block, uncut. As for an uncut solid on the fallback routes, the sweep
// route is tried too and kept when it meshes better (its quads are unstructured, but the
// single block's layers follow the arch with worse angles). On the box the single block wins.
TEST(HexMeshSweepRoute, OneMedialBlockGivesWayToABetterSweep) {
  const auto& run = pipeline_run(test::model_path("hexme/s09o_bridge.step"));
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  const auto& r = run.network.fields.medial.report;
  EXPECT_EQ(r.at("partition").at("surfaces"), 0);
  EXPECT_EQ(r.at("route"), "medial, then sweep");
  EXPECT_NE(r.at("sweep").at("because").get<std::string>().find("single block meshes worse"), std::string::npos);
  EXPECT_GT(run.quality.min_scaled_jacobian, 0.7);
  const auto& box = pipeline_run("builtin:box");
  ASSERT_TRUE(box.failure.empty()) << box.failure;
  EXPECT_EQ(box.network.fields.medial.report.at("route"), "medial");
  EXPECT_EQ(box.network.fields.medial.report.at("sweep").at("why_not"), "the medial route's single block meshes better");
  EXPECT_GT(box.quality.min_scaled_jacobian, 0.999);
}

// The flip prism: its partition surfaces close (the cut where its Type-1 line leaves the axis
// included), so the medial route splits it, but into regions that are not blocks: around its
// positive line, the sheets of the two corners under 45° are partition surfaces (5 in all),
// and the regions between them and the faces have a triangular section. Uncut, it is one swept block
// between its end triangles (a twisted one), which the structured mesher meshes better than
// the sweep route does.
TEST(HexMeshSweepRoute, FlipPrismIsOneSweptBlockAfterTheMedialRouteFails) {
  const auto& run = pipeline_run("builtin:flip_prism");
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  const auto& r = run.network.fields.medial.report;
  EXPECT_EQ(r.at("route"), "medial, then one block");
  EXPECT_NE(r.at("one_block").at("because").get<std::string>().find("is not a block"), std::string::npos);
  EXPECT_EQ(r.at("one_block").at("kind"), "swept");
  EXPECT_EQ(r.at("sweep").at("why_not"), "the solid as one block meshes better");
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Swept), 1);
  // Against the sweep route's own mesh of it.
  std::string why;
  const auto swept = hexmesh::sweep_mesh(run.network.fields.medial.solid, run.network.fields.medial.boundary,
                                         hexmesh::HexMeshParams{}, why, {});
  ASSERT_TRUE(swept.has_value()) << why;
  geometry::ExactGeometry exact(run.network.fields.medial.solid, run.network.fields.medial.boundary);
  const auto qs = hexmesh::assess_quality(
      swept->mesh.mesh, [&](const geometry::Vec3& p) { return exact.distance_to_boundary_fast(p); }, 0.25 * swept->mesh.size);
  EXPECT_GE(run.quality.min_scaled_jacobian, qs.min_scaled_jacobian - 0.01);
  EXPECT_GT(run.quality.avg_scaled_jacobian, qs.avg_scaled_jacobian);
}

// A convex polyhedron with three faces at every corner that is no sweep (HexMe s04o, a
// tetrahedron, and s06o, a dodecahedron: the medial route finds no singularity on them, and
// leaves one region) is split at its corners: one mappable block per corner, each holding its
// corner, and the report says why the medial and sweep routes did not do it.
TEST(HexMeshCornerRoute, PolyhedraAreOneBlockPerCorner) {
  for (const char* m : {"hexme/s04o_tetrahedron.step", "hexme/s06o_dodecahedron.step"}) {
    const auto& run = pipeline_run(test::model_path(m));
    ASSERT_TRUE(run.failure.empty()) << m << ": " << run.failure;
    const auto& r = run.network.fields.medial.report;
    EXPECT_EQ(r.at("route"), "medial, then corner blocks") << m;
    EXPECT_NE(r.at("sweep").at("why_not").get<std::string>().find("nor is it one sweep"), std::string::npos) << m;
    EXPECT_EQ(r.at("corners").at("because").get<std::string>().rfind("decompose: region 0 is not a block", 0), 0u)
        << m;
    const auto& boundary = run.network.fields.medial.boundary;
    EXPECT_EQ(r.at("corners").at("cut_faces").get<size_t>(), boundary.edges.size()) << m;
    ASSERT_EQ(run.blocks.blocks.size(), boundary.vertices.size()) << m;
    EXPECT_EQ(run.blocks.count(decompose::BlockKind::Mappable), static_cast<int>(boundary.vertices.size())) << m;
    // Each block holds one corner: the one nearest its centroid, a different one for each.
    std::set<size_t> nearest;
    for (const auto& b : run.blocks.blocks) {
      size_t best = 0;
      for (size_t v = 1; v < boundary.vertices.size(); ++v)
        if ((boundary.vertices[v].point - b.centroid).norm() < (boundary.vertices[best].point - b.centroid).norm())
          best = v;
      nearest.insert(best);
    }
    EXPECT_EQ(nearest.size(), boundary.vertices.size()) << m;
    // Corners of 60° (the tetrahedron's faces) and 108° (the dodecahedron's) bound the worst hex.
    EXPECT_GE(run.quality.min_scaled_jacobian, 0.68) << m;
  }
}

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

// The long triangular prism's three blocks have 60° and 120° corners, which transfinite
// interpolation spreads over every hex (mean scaled Jacobian 0.93); smoothing keeps the lean at
// the corners and brings the mean over the paper's 0.94.
TEST(HexMeshSmoothing, LongPrismMeetsTheAverageBar) {
  const auto& run = pipeline_run("builtin:long_prism");
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  const auto& st = run.mesh->smoothing;
  EXPECT_GT(st.moves, 0);
  EXPECT_LT(st.avg_before, 0.94);
  EXPECT_GE(st.avg_after, 0.94);
  EXPECT_NEAR(st.avg_after, run.quality.avg_scaled_jacobian, 1e-12);
}

// Paper Fig. 15: the half-disc's two negative singularities and their separatrices cut it into
// four quadrilateral blocks, each one layer of hexes through the thickness at the default size.
TEST(HexMeshPaperCases, HalfDiscIsFourMappedBlocks) {
  const auto& run = pipeline_run("builtin:half_disc");
  ASSERT_TRUE(run.failure.empty()) << run.failure;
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
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  const auto& sing = run.network.fields.singularities;
  EXPECT_EQ(sing.positive, 6);
  EXPECT_EQ(sing.negative, 2);
  EXPECT_FALSE(run.network.network.crossings.empty());
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Mappable), static_cast<int>(run.blocks.blocks.size()));
  EXPECT_GE(run.quality.min_scaled_jacobian, 0.68);
  EXPECT_GE(run.quality.avg_scaled_jacobian, 0.94);
}

// The disc's four negative singularities: the separatrices between neighbouring ones (each
// traced once, captured by the point it heads for) close a central block, and one separatrix
// from each runs to the rim: five blocks, none a lens between two copies of one separatrix.
TEST(HexMeshPaperCases, DiscIsACentralBlockAndFourAround) {
  const auto& run = pipeline_run("builtin:disc");
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  EXPECT_EQ(run.network.fields.singularities.lines.size(), 4u);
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
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  ASSERT_TRUE(run.mesh.has_value());
  const auto& d = run.blocks;
  EXPECT_EQ(d.count(decompose::BlockKind::Mappable), static_cast<int>(d.blocks.size()));
  EXPECT_EQ(d.invalid_blocks, 0);
  EXPECT_EQ(d.internal_faces, 0);
  EXPECT_EQ(run.quality.inverted, 0);
  EXPECT_EQ(run.quality.nonconformal_faces, 0);
  const auto& b = run.network.fields.medial.boundary;
  EXPECT_LE(std::abs(run.quality.volume - b.volume) / b.volume, 0.005);
  EXPECT_GE(run.quality.min_scaled_jacobian, 0.6);
  EXPECT_GE(run.quality.avg_scaled_jacobian, 0.94);
}

namespace {

/// Checks that `run` cut `hole_cuts` O-grid faces and made `blocks` blocks, all mapped; their
/// volumes, sorted.
std::vector<double> mapped_o_grid_volumes(const app::PipelineRun& run, int hole_cuts, int blocks) {
  EXPECT_EQ(run.blocks.hole_cuts, hole_cuts);
  EXPECT_EQ(static_cast<int>(run.blocks.blocks.size()), blocks);
  EXPECT_EQ(run.blocks.count(decompose::BlockKind::Mappable), blocks);
  std::vector<double> v;
  for (const auto& b : run.blocks.blocks) v.push_back(b.volume);
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

// The block with a through hole has no singularity, so no partition surface reaches the hole:
// a ring O-grid around it (a plane parallel to each side, half-planes from the axis to the
// ring's corners) makes four ring blocks with 45° corners and eight boxes around them, and
// meets the paper's bar for this part (0.69 / 0.94).
TEST(HexMeshHoleCuts, BlockWithHoleIsARingOGrid) {
  const auto& run = pipeline_run("builtin:block_hole");
  ASSERT_TRUE(run.failure.empty()) << run.failure;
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

// A round plate with one centred hole has no singularity and no corner to cut towards: four
// half-planes at right angles from the hole's axis (made once, though both caps see the
// hole) make four ring sectors, meshed with no hex worse than 0.9.
TEST(HexMeshHoleCuts, RoundPlateWithOneHoleIsFourRingSectors) {
  const auto& run = pipeline_run("builtin:plate_holes:holes=1");
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  const std::vector<double> v = mapped_o_grid_volumes(run, 4, 4);
  ASSERT_FALSE(v.empty());
  EXPECT_LT(v.back() - v.front(), 3e-3 * v.back()) << "four congruent sectors";
  EXPECT_GE(run.quality.min_scaled_jacobian, 0.9);
}

// Cuts at concave edges: the L-bracket is three boxes, the plate with a boss ten (nine plate
// pieces under the boss's side planes, and the boss), all with unit scaled Jacobian.
TEST(HexMeshConcaveCuts, LBracketAndBossAreBoxes) {
  const auto& l = pipeline_run("builtin:l_bracket");
  ASSERT_TRUE(l.failure.empty()) << l.failure;
  EXPECT_EQ(l.blocks.blocks.size(), 3u);
  EXPECT_NEAR(l.quality.min_scaled_jacobian, 1.0, 1e-9);
  const auto& p = pipeline_run("builtin:plate_boss");
  ASSERT_TRUE(p.failure.empty()) << p.failure;
  EXPECT_EQ(p.blocks.blocks.size(), 10u);
  EXPECT_NEAR(p.quality.min_scaled_jacobian, 1.0, 1e-9);
}

// The structured mesher and Gmsh's transfinite meshes give the same mesh on blocks of six
// four-curve faces: same counts, same quality.
TEST(HexMeshMeshers, StructuredAndGmshAgreeOnTheLBracket) {
  const auto& run = pipeline_run("builtin:l_bracket");
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  hexmesh::HexMeshParams p;
  p.mesher = hexmesh::Mesher::Gmsh;
  const auto g = hexmesh::mesh_blocks(run.blocks, run.network.fields.medial.boundary.diagonal, p);
  EXPECT_EQ(g.mesh.hexes.size(), run.mesh->mesh.hexes.size());
  EXPECT_EQ(g.mesh.nodes.size(), run.mesh->mesh.nodes.size());
  EXPECT_EQ(g.curve_classes, run.mesh->curve_classes);
}

// mesh.msh opens in Gmsh with every hex and one physical volume per block.
TEST(HexMeshOutput, GmshReadsTheMeshBack) {
  const auto& run = pipeline_run("builtin:half_disc");
  ASSERT_TRUE(run.mesh.has_value());
  for (double version : {4.1, 2.2}) {
    const auto path = test::temp_path("mesh-" + std::to_string(version) + ".msh");
    std::ofstream(path) << hexmesh::write_msh(run.mesh->mesh, version);
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::open(path.string());
    std::vector<std::size_t> tags, nodes;
    gmsh::model::mesh::getElementsByType(5, tags, nodes);
    gmsh::vectorpair groups;
    gmsh::model::getPhysicalGroups(groups, 3);
    gmsh::finalize();
    std::filesystem::remove(path);
    EXPECT_EQ(tags.size(), run.mesh->mesh.hexes.size()) << "version " << version;
    EXPECT_EQ(groups.size(), run.blocks.blocks.size()) << "version " << version;
  }
}

// The structured mesher's swept blocks: a pentagonal plate cut by one plane into a pentagonal
// prism (a swept block: its source quad-meshed by Gmsh within its edges' nodes, extruded) and a
// quadrilateral one (a mapped block) sharing the cut face. The mesh is conformal across it and
// keeps the plate's volume and boundary; the plate alone (one swept block) too.
TEST(StructuredMesher, SweptBlockNextToAMappedOne) {
  using V = Eigen::Vector3d;
  const auto solid = geometry::load_solid("builtin:short_prism:n=5");
  const auto boundary = geometry::build_boundary_model(solid);
  const auto& bb = boundary.bbox;
  const double x = bb.min().x() + 0.65 * bb.sizes().x();
  const double y0 = bb.min().y() - 1, y1 = bb.max().y() + 1, z0 = bb.min().z() - 1, z1 = bb.max().z() + 1;
  const geometry::RuledStrip plane{{V(x, y0, z1), V(x, y1, z1)}, {V(x, y0, z0), V(x, y1, z0)}, 0};
  const double h = boundary.diagonal / 25;
  geometry::ExactGeometry exact(solid, boundary);
  for (const bool cut : {true, false}) {
    const auto faces = cut ? geometry::make_ruled_faces({plane}, nullptr, 1e-3 * boundary.diagonal) : geometry::FaceSet{};
    const auto d = decompose::decompose_solid(solid, boundary, faces, {});
    ASSERT_TRUE(d.problem.empty()) << d.problem;
    ASSERT_EQ(d.blocks.size(), cut ? 2u : 1u);
    EXPECT_EQ(d.count(decompose::BlockKind::Swept), 1);
    EXPECT_EQ(d.count(decompose::BlockKind::Mappable), cut ? 1 : 0);
    const auto m = hexmesh::mesh_blocks_structured(d, h, 0.4);
    std::vector<int> per_block(d.blocks.size(), 0);
    for (auto id : m.mesh.block) ++per_block.at(id.index());
    for (int n : per_block) EXPECT_GT(n, 0);
    const auto q = hexmesh::assess_quality(
        m.mesh, [&](const geometry::Vec3& p) { return exact.distance_to_boundary_fast(p); }, 0.25 * h);
    EXPECT_EQ(q.inverted, 0) << (cut ? "cut" : "whole");
    EXPECT_EQ(q.nonconformal_faces, 0) << (cut ? "cut" : "whole");
    EXPECT_NEAR(q.volume, boundary.volume, 1e-9 * boundary.volume);
    EXPECT_LE(q.max_boundary_distance / boundary.diagonal, 1e-6);
    EXPECT_NEAR(q.boundary_area, boundary.area, 1e-9 * boundary.area);
    EXPECT_GE(q.min_scaled_jacobian, 0.3);
  }
}

// With five times the default diffusion in the cross fields, the plate with holes' separatrices
// pass the singular points further aside; a trace meeting another line near the seam where
// that line goes on into the hole's sheets must still cross it there rather than end on it
// (ending left a T-junction: 14 quads on one side of a block face and not on the other).
TEST(HexMeshOnModelStrongDiffusion, PlateWithHolesStaysConformal) {
  app::RunOptions opt;
  opt.network.fields.medial.check_stride = 50;
  opt.sweep_fallback = opt.corner_fallback = false;
  opt.network.fields.crossfield.diffusion_steps = 10;
  opt.network.fields.crossfield.diffusion_area = 0.01;
  auto run = app::run_pipeline("builtin:plate_holes", opt, {});
  ASSERT_TRUE(run.mesh.has_value()) << run.report().value("error", "");
  EXPECT_EQ(run.quality.nonconformal_faces, 0);
  EXPECT_EQ(run.quality.inverted, 0);
  EXPECT_GE(run.quality.min_scaled_jacobian, 0.3);
}

// A swept region that is no straight extrusion (the flip prism: its section's third corner
// moves as the twisted side opens) is meshed layer by layer, the inner nodes following the
// side faces by mean-value coordinates: a valid, conformal mesh of the solid.
TEST(StructuredMesher, TwistedSweepFollowsItsSides) {
  const auto solid = geometry::load_solid("builtin:flip_prism");
  const auto boundary = geometry::build_boundary_model(solid);
  const auto d = decompose::decompose_solid(solid, boundary, geometry::FaceSet{}, {});
  ASSERT_EQ(d.blocks.size(), 1u);
  ASSERT_EQ(d.count(decompose::BlockKind::Swept), 1);
  const double h = boundary.diagonal / 25;
  const auto m = hexmesh::mesh_blocks_structured(d, h, 0.4);
  geometry::ExactGeometry exact(solid, boundary);
  const auto q = hexmesh::assess_quality(
      m.mesh, [&](const geometry::Vec3& p) { return exact.distance_to_boundary_fast(p); }, 0.25 * h);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_EQ(q.nonconformal_faces, 0);
  std::cout << "flip prism as one twisted sweep: " << m.mesh.hexes.size() << " hexes, scaled Jacobian "
            << q.min_scaled_jacobian << " / " << q.avg_scaled_jacobian << ", volume error "
            << std::abs(q.volume - boundary.volume) / boundary.volume << "\n";
  // The twisted side is a ruled face (a bilinear patch), which the hexes' faces follow.
  EXPECT_NEAR(q.volume, boundary.volume, 1e-5 * boundary.volume);
  EXPECT_NEAR(q.boundary_area, boundary.area, 1e-5 * boundary.area);
  EXPECT_LE(q.max_boundary_distance / boundary.diagonal, 1e-3);
  // Its 40° edge caps it at sin 40° = 0.64.
  EXPECT_GE(q.min_scaled_jacobian, 0.5);
  // Every node of the last layer is on the target's plane (z = length): as many there as on
  // the source's (z = 0).
  int on_source = 0, on_target = 0;
  for (const auto& x : m.mesh.nodes) {
    on_source += std::abs(x.z() - boundary.bbox.min().z()) < 1e-9 * boundary.diagonal;
    on_target += std::abs(x.z() - boundary.bbox.max().z()) < 1e-9 * boundary.diagonal;
  }
  EXPECT_GT(on_source, 3);
  EXPECT_EQ(on_target, on_source);
}
