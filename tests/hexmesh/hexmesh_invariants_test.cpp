// Stage 7 on whole models of the binary's kind: all hex, none inverted, conformal, volume and
// boundary kept, quality bars met, every block meshed, and one route's mesh kept.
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

struct Case {
  std::string input;
  double min_sj;  ///< the bar: 0.68 on the paper's kinds of parts, 0.3 elsewhere
  double avg_sj;  ///< and an average of 0.94 on the paper's kinds
};

std::vector<Case> meshed_cases() {
  const std::vector<Case> all = {{"builtin:box", 0.68, 0.94},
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
          {test::model_path("extra/stepped_shaft.brep"), 0.3, 0}};  std::vector<Case> out;  // those of this binary's kind (built-in or file)
  const bool builtins = test::models().front().rfind("builtin:", 0) == 0;
  for (const auto& c : all)
    if ((c.input.rfind("builtin:", 0) == 0) == builtins) out.push_back(c);
  return out;
}

}  // namespace

class HexMeshOnModel : public ::testing::TestWithParam<Case> {};

TEST_P(HexMeshOnModel, AllHexConformalAndFaithful) {
  const auto& c = GetParam();
  const auto& run = pipeline_run(c.input);
  ASSERT_FALSE(run.failure) << run.failure->what();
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
  const auto& b = run.boundary;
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
  // The routes tried: exactly one meshed, and it is the report's route.
  int meshed = 0;
  for (const auto& a : run.routes) meshed += a.outcome == app::RouteOutcome::Meshed;
  EXPECT_EQ(meshed, 1);
  const std::string route = run.report.at("route");
  for (const auto& a : run.routes)
    if (a.outcome == app::RouteOutcome::Meshed) {
      EXPECT_EQ(route.substr(route.size() - a.name.size()), a.name);
      EXPECT_TRUE(a.reason.empty()) << a.reason;
    } else {
      EXPECT_FALSE(a.reason.empty()) << a.name;
    }
}

// The mesh's groups for solvers: every outer quad on a CAD face, each face's group covering its
// area, and along every CAD edge a chain of mesh edges as long as the edge.
TEST_P(HexMeshOnModel, GroupsFollowTheCadFacesAndEdges) {
  const auto& run = pipeline_run(GetParam().input);
  ASSERT_TRUE(run.mesh.has_value());
  const auto& g = run.groups;
  const auto& b = run.boundary;
  const auto& m = run.mesh->mesh;
  EXPECT_EQ(g.unassigned_quads, 0);
  EXPECT_EQ(g.blocks, static_cast<int>(run.blocks.blocks.size()));
  size_t quads = 0;
  std::set<FaceId> grouped;
  for (const auto& s : g.surfaces) {
    quads += s.quads.size();
    double area = 0, cad = 0;
    for (const auto& q : s.quads) {
      const geometry::Vec3 d02 = m.nodes[q[2]] - m.nodes[q[0]];
      area += 0.5 * (d02.cross(m.nodes[q[1]] - m.nodes[q[0]]).norm() + d02.cross(m.nodes[q[3]] - m.nodes[q[0]]).norm());
      // Outward: the normal points away from the solid.
      const geometry::Vec3 c = (m.nodes[q[0]] + m.nodes[q[1]] + m.nodes[q[2]] + m.nodes[q[3]]) / 4;
      const geometry::Vec3 n = d02.cross(m.nodes[q[3]] - m.nodes[q[1]]);
      EXPECT_FALSE(test::exact_of(GetParam().input).is_inside(c + 1e-3 * b.diagonal * n.normalized())) << s.name;
    }
    for (const FaceId f : s.faces) {
      cad += b.face(f).area;
      grouped.insert(f);
    }
    EXPECT_NEAR(area, cad, 0.02 * cad) << s.name;
  }
  EXPECT_EQ(quads, static_cast<size_t>(run.quality.boundary_quads));
  EXPECT_EQ(grouped.size(), b.faces.size());
  EXPECT_TRUE(g.edges_not_followed.empty()) << g.edges_not_followed.size() << " CAD edges not followed, first "
                                            << (g.edges_not_followed.empty() ? -1 : g.edges_not_followed[0].value);
  for (const auto& c : g.curves) {
    double length = 0;
    for (const auto& l : c.lines) length += (m.nodes[l[1]] - m.nodes[l[0]]).norm();
    const double cad = b.edge(c.edge).length;
    EXPECT_LE(length, cad * (1 + 1e-6)) << c.name << ": chords are no longer than their arcs";
    EXPECT_GE(length, 0.99 * cad) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, HexMeshOnModel, ::testing::ValuesIn(meshed_cases()),
                         [](const auto& info) { return test::model_name(info.param.input); });
