// The result does not depend on the model's units: every built-in model scaled by powers of two
// gives the same blocks and mesh, and the written outputs are in the model's own units and place.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "app/pipeline.h"
#include "geometry/geometry.h"
#include "pipeline_cache.h"
#include "test_support.h"

using namespace mhx;

namespace {

/// `spec` transformed by `t`, as a BREP file (a user's file, read back by the loader).
std::string copy_file(const std::string& spec, const geometry::Transform& t, const std::string& tag) {
  const std::filesystem::path path = test::temp_path(test::model_name(spec) + "_" + tag + ".brep");
  geometry::write_brep(geometry::transformed(geometry::load_solid(spec), t), path);
  return path.string();
}

}  // namespace

class Invariance : public ::testing::TestWithParam<std::string> {};

// A part in units far out of the working range (kWorkingRange) is scaled into it by a power of
// two: exact in floating point, so that in memory (a file would round it: BREP and STEP carry 15
// digits, and the stages' ties break by the last ones) the copies at 2^12 and 2^18 of a part
// become one normalised solid and give one mesh: the same route, blocks, nodes and hexes, the
// quality to 1e-3. (Some rounding is left: the plates' smoothed nodes differ by up to 1e-5 of
// the diagonal.) (Scaled down, OpenCASCADE keeps
// vertex and edge tolerances at 1e-7 or more: the copy is another solid.)
TEST_P(Invariance, PowerOfTwoUnitsGiveTheSameMesh) {
  const std::string spec = GetParam();
  std::vector<app::Run> runs;
  for (const double scale : {4096.0, 262144.0}) {
    geometry::Transform t;
    t.scale = scale;
    runs.push_back(app::run_pipeline(geometry::transformed(geometry::load_solid(spec), t), app::Options(), Context()));
  }
  const app::Run &large = runs[0], &small = runs[1];
  EXPECT_EQ(large.solid.normalisation.scale * 4096, small.solid.normalisation.scale * 262144) << spec;
  EXPECT_EQ(large.report.at("route"), small.report.at("route")) << spec;
  EXPECT_EQ(static_cast<bool>(large.failure), static_cast<bool>(small.failure)) << spec;
  EXPECT_EQ(large.blocks.blocks.size(), small.blocks.blocks.size()) << spec;
  if (!large.mesh || !small.mesh) return;
  EXPECT_EQ(large.mesh->mesh.nodes.size(), small.mesh->mesh.nodes.size()) << spec;
  EXPECT_EQ(large.mesh->mesh.hexes, small.mesh->mesh.hexes) << spec;
  EXPECT_NEAR(large.quality.min_scaled_jacobian, small.quality.min_scaled_jacobian, 1e-3) << spec;
  EXPECT_NEAR(large.quality.avg_scaled_jacobian, small.quality.avg_scaled_jacobian, 1e-3) << spec;
}

INSTANTIATE_TEST_SUITE_P(Models, Invariance, ::testing::ValuesIn(test::builtin_specs()),
                         [](const auto& info) { return test::model_name(info.param); });

// A part in other units, read from a file: the prisms scaled by 1024 and 1e3 and written as BREP
// are normalised back within a power of two of their size, their last digits rounded. Their
// partition faces, which follow the strips to 1e-3 of the diagonal, cut the solid only at the
// looser fuzzy value, and there the splitter left some edges' tolerances below their pcurves'
// distance from the curve (invalid regions, so the medial route failed: one block). With those
// tolerances raised they keep the route and blocks of the model as given.
TEST(InvarianceFiles, ScaledPrismFilesKeepTheirBlocks) {
  for (const auto& [spec, scale] : {std::pair<std::string, double>{"builtin:long_prism", 1024},
                                    std::pair<std::string, double>{"builtin:short_prism", 1e3}}) {
    const auto& given = test::pipeline_run(spec);
    ASSERT_FALSE(given.failure) << spec;
    geometry::Transform t;
    t.scale = scale;
    const std::string path = copy_file(spec, t, "scaled");
    const app::Run copy = app::run_pipeline(path, app::Options(), Context());
    std::filesystem::remove(path);
    ASSERT_FALSE(copy.failure) << spec << ": " << copy.failure->what();
    EXPECT_EQ(copy.report.at("route"), given.report.at("route")) << spec;
    EXPECT_EQ(copy.blocks.blocks.size(), given.blocks.blocks.size()) << spec;
    EXPECT_EQ(copy.blocks.invalid_blocks, 0) << spec;
  }
}

// The round plate with a boss, from files scaled by 1e-3 and moved by 1e4 diagonals: the traces
// captured by the singular points next to the boss's foot bend their last stretch towards them,
// and those points must carry the triangles now under them, or the smoothing's walks start
// from the old ones and throw the points up to 0.4 away (folds in the lines and the partition
// faces: two blocks with 42 to 49 inverted hexes). Both copies keep the blocks of the model.
TEST(InvarianceFiles, RoundPlateWithABossKeepsItsBlocksScaledAndMoved) {
  const std::string spec = "builtin:disc_boss";
  const auto& given = test::pipeline_run(spec);
  ASSERT_FALSE(given.failure) << given.failure->what();
  geometry::Transform small, far;
  small.scale = 1e-3;
  far.shift = Eigen::Vector3d(1, -0.7, 0.4).normalized() * 1e4 * given.boundary.diagonal;
  for (const auto& [t, tag] : {std::pair{small, "small"}, std::pair{far, "far"}}) {
    const std::string path = copy_file(spec, t, tag);
    const app::Run copy = app::run_pipeline(path, app::Options(), Context());
    std::filesystem::remove(path);
    ASSERT_FALSE(copy.failure) << tag << ": " << copy.failure->what();
    EXPECT_EQ(copy.report.at("route"), given.report.at("route")) << tag;
    EXPECT_EQ(copy.blocks.blocks.size(), given.blocks.blocks.size()) << tag;
    EXPECT_EQ(copy.quality.inverted, 0) << tag;
  }
}

namespace {

/// The points of a VTK XML file medialhex wrote (ASCII, one point per line).
std::vector<geometry::Vec3> vtu_points(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.find("<Points>") == std::string::npos) {
  }
  std::getline(in, line);  // the DataArray tag
  std::vector<geometry::Vec3> out;
  while (std::getline(in, line) && line.find("</DataArray>") == std::string::npos) {
    std::istringstream s(line);
    geometry::Vec3 p;
    s >> p.x() >> p.y() >> p.z();
    out.push_back(p);
  }
  return out;
}

/// The values of point array `name` of a VTK XML file medialhex wrote.
std::vector<double> vtu_point_array(const std::filesystem::path& path, const std::string& name) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && line.find("Name=\"" + name + "\"") == std::string::npos) {
  }
  std::vector<double> out;
  double v;
  while (std::getline(in, line) && line.find("</DataArray>") == std::string::npos) {
    std::istringstream s(line);
    while (s >> v) out.push_back(v);
  }
  return out;
}

}  // namespace

// The stages work on the normalised solid; what `run` writes is in the model's units and
// place: a copy of the block with a hole scaled by 1e3 and moved far away gets the report's
// volume, area and diagonal of the copy as loaded, its default size from that diagonal, a
// given --size in its units, medial radii that are distances to its boundary, and mesh nodes
// on it.
TEST(InvarianceOutputs, FilesAreInModelUnits) {
  namespace fs = std::filesystem;
  geometry::Transform t;
  t.scale = 1e3;
  t.shift = Eigen::Vector3d(3e7, -2e7, 1e7);
  const std::string spec = "builtin:block_hole";
  const std::string path = copy_file(spec, t, "outputs");
  const geometry::Solid solid = geometry::load_solid(path);
  const geometry::BoundaryModel model = geometry::build_boundary_model(solid);
  const geometry::ExactGeometry exact(solid, model);
  const fs::path out = test::temp_path("outputs_run");
  const nlohmann::json r = app::run_command(path, out.string(), app::Options(), Context());

  EXPECT_NEAR(r.at("boundary").at("volume").get<double>(), model.volume, 1e-9 * model.volume);
  EXPECT_NEAR(r.at("boundary").at("area").get<double>(), model.area, 1e-9 * model.area);
  EXPECT_NEAR(r.at("boundary").at("diagonal").get<double>(), model.diagonal, 1e-9 * model.diagonal);
  EXPECT_NEAR(r.at("boundary").at("equivalent_diagonal").get<double>(), model.equivalent_diagonal,
              1e-6 * model.diagonal);
  EXPECT_NEAR(r.at("hex").at("size").get<double>(), model.equivalent_diagonal / 25, 1e-6 * model.diagonal);
  const auto& offset = r.at("boundary").at("normalisation").at("offset");
  // The centre of mass rounded to a multiple of the power of two above the equivalent diagonal.
  EXPECT_LE((geometry::Vec3(offset[0], offset[1], offset[2]) - model.bbox.center()).norm(),
            model.bbox.diagonal().norm() / 2 + 2 * model.equivalent_diagonal);

  // Medial radii: distances from their points to the boundary of the copy.
  const auto points = vtu_points(out / "medial_surfaces.vtu");
  const auto radius = vtu_point_array(out / "medial_surfaces.vtu", "radius");
  ASSERT_EQ(points.size(), radius.size());
  ASSERT_FALSE(points.empty());
  for (size_t i = 0; i < points.size(); i += 97)
    EXPECT_NEAR(exact.distance_to_boundary_fast(points[i]), radius[i], 1e-6 * model.diagonal) << "point " << i;
  const auto& worst = r.at("medial").at("worst_point");
  const auto& wp = worst.at("position");
  EXPECT_NEAR(exact.distance_to_boundary_fast(geometry::Vec3(wp[0], wp[1], wp[2])), worst.at("radius").get<double>(),
              1e-6 * model.diagonal);

  // The block's partition surfaces close: no open border, so no place of one (a zero in
  // normalised coordinates would be the normalisation's offset in the model's).
  const auto& open = r.at("partition").at("open_border");
  EXPECT_EQ(open.at("length").get<double>(), 0);
  EXPECT_FALSE(open.contains("worst_at"));

  // Mesh nodes: inside the copy's box, on its boundary where the mesh's boundary is.
  const auto nodes = vtu_points(out / "mesh.vtu");
  ASSERT_EQ(nodes.size(), r.at("hex").at("nodes").get<size_t>());
  const geometry::Vec3 margin = geometry::Vec3::Constant(1e-6 * model.diagonal);
  const geometry::Box3 box(model.bbox.min() - margin, model.bbox.max() + margin);
  for (const auto& p : nodes) ASSERT_TRUE(box.contains(p)) << p.transpose();
  fs::remove_all(out);

  // A size given in the copy's units: the same mesh as the model at its own size.
  app::Options sized;
  sized.mesh.size = 0.3;
  const app::Run own = app::run_pipeline(spec, sized, Context());
  sized.mesh.size = 0.3 * t.scale;
  const app::Run copy = app::run_pipeline(path, sized, Context());
  ASSERT_FALSE(own.failure);
  ASSERT_FALSE(copy.failure);
  EXPECT_EQ(copy.mesh->mesh.hexes.size(), own.mesh->mesh.hexes.size());
  fs::remove(path);
}

// docs/report.md names each key's unit; every key in model units (but the normalisation, which
// is written so) is mapped back, and no other key is: set to 1 in a report of a solid
// normalised by scale 2 about (1, 1, 1), lengths become 0.5, areas 0.25, volumes 0.125 and
// positions (1.5, 1.5, 1.5); unitless values stay 1.
TEST(InvarianceOutputs, EveryReportKeyInModelUnitsIsMapped) {
  std::ifstream doc(std::string(MEDIALHEX_MODELS_DIR) + "/../docs/report.md");
  ASSERT_TRUE(doc) << "docs/report.md";
  struct Key {
    std::string pointer, unit;
  };
  std::vector<Key> keys;
  std::string line;
  while (std::getline(doc, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream row(line.substr(1));
    for (std::string cell; std::getline(row, cell, '|');) cells.push_back(cell);
    if (cells.size() < 3) continue;
    std::string key = cells[0].substr(cells[0].find('`') + 1);
    key = key.substr(0, key.find('`'));
    if (key.find("[]") != std::string::npos || key.find('<') != std::string::npos ||
        key.rfind("boundary.normalisation", 0) == 0 || key.rfind("time.", 0) == 0)
      continue;
    std::string pointer = "/" + key;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    const std::string unit = cells[2].substr(1, cells[2].size() - 2);
    keys.push_back({pointer, unit});
  }
  ASSERT_GT(keys.size(), 100u);
  geometry::Normalisation n;
  n.scale = 2;
  n.centre = geometry::Vec3(1, 1, 1);
  int in_model_units = 0;
  for (const Key& k : keys) {
    nlohmann::json report;
    const bool position = k.unit == "model units" && k.pointer.find("position") != std::string::npos;
    const bool at = k.unit == "model units" && k.pointer.size() > 3 && k.pointer.substr(k.pointer.size() - 3) == "_at";
    const nlohmann::json::json_pointer pointer(k.pointer);
    if (position || at)
      report[pointer] = {1.0, 1.0, 1.0};
    else
      report[pointer] = 1.0;
    const nlohmann::json mapped = app::report_in_model_units(report, n).at(pointer);
    if (position || at) {
      EXPECT_EQ(mapped, nlohmann::json({1.5, 1.5, 1.5})) << k.pointer;
    } else if (k.unit.rfind("model units", 0) == 0) {
      const int dimension = k.unit == "model units³" ? 3 : k.unit == "model units²" ? 2 : 1;
      EXPECT_DOUBLE_EQ(mapped.get<double>(), std::pow(0.5, dimension)) << k.pointer << " (" << k.unit << ")";
    } else {
      EXPECT_EQ(mapped.get<double>(), 1.0) << k.pointer << " (" << k.unit << ")";
    }
    in_model_units += k.unit.rfind("model units", 0) == 0;
  }
  EXPECT_GE(in_model_units, 9);
}
