// Hex meshes of built-in models: smoothing, both meshers, Gmsh reading the mesh files back, swept
// blocks next to mapped ones, twisted sweeps, strong diffusion.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <gmsh.h>
#include <map>
#include <memory>
#include <numbers>
#include <set>

#include "core/error.h"
#include "decompose/corner_cuts.h"
#include "geometry/geometry.h"
#include "geometry/ruled_faces.h"
#include "hexmesh/block_mesher.h"
#include "hexmesh/export.h"
#include "hexmesh/sweep_mesher.h"
#include "pipeline_cache.h"
#include "test_support.h"

using namespace mhx;
using test::pipeline_run;

// The long triangular prism's three blocks have 60° and 120° corners, which transfinite
// interpolation spreads over every hex (mean scaled Jacobian 0.93); smoothing keeps the lean at
// the corners and brings the mean over the paper's 0.94.
TEST(HexMeshSmoothing, LongPrismMeetsTheAverageBar) {
  const auto& run = pipeline_run("builtin:long_prism");
  ASSERT_FALSE(run.failure) << run.failure->what();
  const auto& st = run.mesh->smoothing;
  EXPECT_GT(st.moves, 0);
  EXPECT_LT(st.avg_before, 0.94);
  EXPECT_GE(st.avg_after, 0.94);
  EXPECT_NEAR(st.avg_after, run.quality.avg_scaled_jacobian, 1e-12);
}

// The structured mesher and Gmsh's transfinite meshes give the same mesh on blocks of six
// four-curve faces: same counts, same quality.
TEST(HexMeshMeshers, StructuredAndGmshAgreeOnTheLBracket) {
  const auto& run = pipeline_run("builtin:l_bracket");
  ASSERT_FALSE(run.failure) << run.failure->what();
  hexmesh::HexMeshParams p;
  p.mesher = hexmesh::Mesher::Gmsh;
  const auto g = hexmesh::mesh_blocks(run.blocks, run.boundary.diagonal, p);
  EXPECT_EQ(g.mesh.hexes.size(), run.mesh->mesh.hexes.size());
  EXPECT_EQ(g.mesh.nodes.size(), run.mesh->mesh.nodes.size());
  EXPECT_EQ(g.curve_classes, run.mesh->curve_classes);
}

// The files Gmsh reads back (MSH 4.1 and 2.2, UNV, BDF) hold every hex once, and the MSH files
// every group: a physical volume per block and, but in MSH 2.2, the solid; a physical surface
// per surface group with its quads, a physical curve per curve group with its lines.
TEST(HexMeshOutput, GmshReadsEveryFormatBack) {
  const auto& run = pipeline_run("builtin:half_disc");
  ASSERT_TRUE(run.mesh.has_value());
  const auto& g = run.groups;
  size_t quads = 0, lines = 0;
  for (const auto& s : g.surfaces) quads += s.quads.size();
  for (const auto& c : g.curves) lines += c.lines.size();
  ASSERT_GT(g.surfaces.size(), 0u);
  ASSERT_GT(g.curves.size(), 0u);
  for (const auto f : {hexmesh::MeshFormat::Msh41, hexmesh::MeshFormat::Msh22, hexmesh::MeshFormat::Unv,
                       hexmesh::MeshFormat::Bdf}) {
    const auto dir = test::temp_path(std::string("formats-") + to_string(f));
    std::filesystem::create_directories(dir);
    hexmesh::write_mesh_files(dir, run.mesh->mesh, g, {f});
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::open((dir / hexmesh::file_name(f)).string());
    auto count = [](int type) {
      std::vector<std::size_t> tags, nodes;
      gmsh::model::mesh::getElementsByType(type, tags, nodes);
      return tags.size();
    };
    const size_t hexes = count(5), quad_count = count(3), line_count = count(1);
    std::vector<std::size_t> node_tags;
    std::vector<double> coords, params;
    gmsh::model::mesh::getNodes(node_tags, coords, params);
    gmsh::vectorpair volumes, surfaces, curves;
    gmsh::model::getPhysicalGroups(volumes, 3);
    gmsh::model::getPhysicalGroups(surfaces, 2);
    gmsh::model::getPhysicalGroups(curves, 1);
    std::string first_surface;
    if (!surfaces.empty()) gmsh::model::getPhysicalName(2, surfaces[0].second, first_surface);
    gmsh::finalize();
    std::filesystem::remove_all(dir);
    const char* name = to_string(f);
    EXPECT_EQ(hexes, run.mesh->mesh.hexes.size()) << name;
    EXPECT_EQ(node_tags.size(), run.mesh->mesh.nodes.size()) << name;
    if (f == hexmesh::MeshFormat::Unv || f == hexmesh::MeshFormat::Bdf) continue;
    EXPECT_EQ(quad_count, quads) << name;
    EXPECT_EQ(line_count, lines) << name;
    EXPECT_EQ(volumes.size(), run.blocks.blocks.size() + (f == hexmesh::MeshFormat::Msh41 ? 1 : 0)) << name;
    EXPECT_EQ(surfaces.size(), g.surfaces.size()) << name;
    EXPECT_EQ(curves.size(), g.curves.size()) << name;
    EXPECT_EQ(first_surface, g.surfaces[0].name) << name;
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
  app::Options opt;
  opt.check_stride = 50;
  opt.sweep_fallback = opt.corner_fallback = false;
  opt.crossfield.diffusion_steps = 10;
  opt.crossfield.diffusion_area = 0.01;
  auto run = app::run_pipeline("builtin:plate_holes", opt, {});
  ASSERT_TRUE(run.mesh.has_value()) << run.report.value("error", "");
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
