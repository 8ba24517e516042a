// Stage 7's routes on HexMe models: the sweep after the medial route fails, a better sweep over one
// medial block, one block per corner, runs without a mesh that say why.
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

// HexMe s07o (a cube with a quarter-round notch along part of an edge): a 2.5D part whose
// sections need no singular point. The singular triangles of its cross fields are all in
// surface corners at medial vertices (dropped as such), so the medial route has no partition
// surface and cuts at the concave edges only; one of the blocks it gets is swept from a cut face
// it shares with another, which the structured mesher does not take. The sweep route meshes
// the cube, and the report keeps why the first route failed.
TEST(HexMeshSweepRoute, NotchedCubeIsSweptAfterTheMedialRouteFails) {
  const auto& run = pipeline_run(test::model_path("hexme/s07o_notch.step"));
  ASSERT_FALSE(run.failure) << run.failure->what();
  const auto& r = run.report;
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
  ASSERT_FALSE(run.failure) << run.failure->what();
  const auto& r = run.report;
  EXPECT_EQ(r.at("partition").at("surfaces"), 0);
  EXPECT_EQ(r.at("route"), "medial, then sweep");
  EXPECT_NE(r.at("sweep").at("because").get<std::string>().find("single block meshes worse"), std::string::npos);
  EXPECT_GT(run.quality.min_scaled_jacobian, 0.7);
  const auto& box = pipeline_run("builtin:box");
  ASSERT_FALSE(box.failure) << box.failure->what();
  EXPECT_EQ(box.report.at("route"), "medial");
  EXPECT_EQ(box.report.at("sweep").at("why_not"), "the medial route's single block meshes better");
  EXPECT_GT(box.quality.min_scaled_jacobian, 0.999);
}

// A convex polyhedron with three faces at every corner that is no sweep (HexMe s04o, a
// tetrahedron, and s06o, a dodecahedron: the medial route finds no singularity on them, and
// leaves one region) is split at its corners: one mappable block per corner, each holding its
// corner, and the report says why the medial and sweep routes did not do it.
TEST(HexMeshCornerRoute, PolyhedraAreOneBlockPerCorner) {
  for (const char* m : {"hexme/s04o_tetrahedron.step", "hexme/s06o_dodecahedron.step"}) {
    const auto& run = pipeline_run(test::model_path(m));
    ASSERT_FALSE(run.failure) << m << ": " << run.failure->what();
    const auto& r = run.report;
    EXPECT_EQ(r.at("route"), "medial, then corner blocks") << m;
    EXPECT_NE(r.at("sweep").at("why_not").get<std::string>().find("nor is it one sweep"), std::string::npos) << m;
    EXPECT_EQ(r.at("corners").at("because").get<std::string>().rfind("decompose: region 0 is not a block", 0), 0u)
        << m;
    const auto& boundary = run.boundary;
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

// A run that gives no mesh says which stage stopped it and why, and keeps no mesh that the
// checks would pass: on the HexMe models the medial route alone does not decompose.
TEST(Stage7, RunsWithoutAMeshNameTheStage) {
  for (const char* model : {"s04o_tetrahedron.step", "s05o_cube_sphere.step", "s14o_cube_corner_sub_sphere.step"}) {
    const auto& run = pipeline_run(test::model_path(std::string("hexme/") + model), false);
    if (!run.failure) {
      ASSERT_TRUE(run.mesh.has_value()) << model;
      EXPECT_EQ(run.quality.inverted + run.quality.nonconformal_faces, 0) << model;
      continue;
    }
    const std::string what = run.failure->what();
    EXPECT_TRUE(run.failure->stage == "decompose" || run.failure->stage == "hexmesh") << what;
    EXPECT_EQ(what.rfind(run.failure->stage + ": ", 0), 0u) << what;
    EXPECT_EQ(run.report.at("error"), what);
    ASSERT_FALSE(run.routes.empty());
    EXPECT_EQ(run.routes.front().reason, what);
    if (run.mesh) {  // a mesh kept to be looked at must be one the checks reject
      EXPECT_GT(run.quality.inverted + run.quality.nonconformal_faces, 0) << model;
    }
  }
}

// A medial object degenerate at something other than a cylinder (HexMe s17o, a sphere: every
// ball touches it along a circle or at its centre along the whole sphere) stops at stage 2,
// naming the face and the kind of surface, before any block is made.
TEST(Stage7, DegenerateMedialObjectOtherThanACylinderStopsAtStageTwo) {
  app::Options opt;
  opt.check_stride = 50;
  try {
    app::run_pipeline(test::model_path("hexme/s17o_sphere.step"), opt, {});
    ADD_FAILURE() << "s17o went through stage 2";
  } catch (const StageError& e) {
    EXPECT_EQ(e.stage, "medial");
    EXPECT_NE(std::string(e.what()).find("degenerate medial object at face 0, a sphere"), std::string::npos)
        << e.what();
  }
}
