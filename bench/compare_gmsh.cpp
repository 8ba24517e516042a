// The comparison a user would make: for each model, `medialhex run` against Gmsh's own automatic
// all-hex route (a tetrahedral mesh with every tetrahedron subdivided into four hexes,
// Mesh.SubdivisionAlgorithm = 2) at about the same number of hexes (its size rescaled until
// the counts are close). Both meshes are measured with medialhex's scaled Jacobian. Prints one
// Markdown table, which `make bench` and `make compare` put into docs/benchmarks.md.
#include <gmsh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/pipeline.h"
#include "hexmesh/hex_mesh.h"

using namespace mhx;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Figures {
  size_t hexes = 0;
  double min_sj = 0, avg_sj = 0, seconds = 0;
};

Figures measure(const hexmesh::HexMesh& m) {
  Figures f;
  f.hexes = m.hexes.size();
  f.min_sj = 1e300;
  double sum = 0;
  for (const auto& h : m.hexes) {
    std::array<hexmesh::Vec3, 8> x;
    for (int j = 0; j < 8; ++j) x[j] = m.nodes[h[j]];
    const double sj = hexmesh::scaled_jacobian(x);
    f.min_sj = std::min(f.min_sj, sj);
    sum += sj;
  }
  f.avg_sj = m.hexes.empty() ? 0 : sum / static_cast<double>(m.hexes.size());
  return f;
}

/// Gmsh's tetrahedra-to-hexahedra mesh of the BREP file at maximum size h.
Figures gmsh_subdivision(const std::string& brep, double h) {
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::model::add("compare");
  gmsh::vectorpair tags;
  gmsh::model::occ::importShapes(brep, tags);
  gmsh::model::occ::synchronize();
  gmsh::option::setNumber("Mesh.MeshSizeMax", h);
  gmsh::option::setNumber("Mesh.MeshSizeMin", 0.1 * h);
  gmsh::option::setNumber("Mesh.SubdivisionAlgorithm", 2);
  const auto t0 = std::chrono::steady_clock::now();
  gmsh::model::mesh::generate(3);
  const double secs = seconds_since(t0);
  hexmesh::HexMesh m;
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, params;
  gmsh::model::mesh::getNodes(node_tags, coords, params, -1, -1, false, false);
  std::size_t max_tag = 0;
  for (auto t : node_tags) max_tag = std::max(max_tag, t);
  std::vector<int> index(max_tag + 1, -1);
  for (size_t i = 0; i < node_tags.size(); ++i) {
    index[node_tags[i]] = static_cast<int>(i);
    m.nodes.emplace_back(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]);
  }
  std::vector<std::size_t> elems, nodes;
  gmsh::model::mesh::getElementsByType(5, elems, nodes);
  for (size_t e = 0; e + 8 <= nodes.size(); e += 8) {
    std::array<int, 8> hex;
    for (int j = 0; j < 8; ++j) hex[j] = index[nodes[e + j]];
    m.hexes.push_back(hex);
  }
  gmsh::finalize();
  Figures f = measure(m);
  f.seconds = secs;
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> inputs;
  for (int i = 1; i < argc; ++i) inputs.emplace_back(argv[i]);
  if (inputs.empty())
    inputs = {"builtin:half_disc",         "builtin:disc",      "builtin:block_hole", "builtin:plate_holes",
              "builtin:short_prism:n=5",   "builtin:long_prism", "builtin:plate_boss", "builtin:l_bracket",
              "builtin:disc_boss",         "builtin:plate_cyl_boss",
              std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s02o_prism.step",
              std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s03o_pentagon.step",
              // The other routes: O-grid (degenerate medial object), sweep, corner blocks.
              std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s11o_cube_cyl.step",
              std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s15o_cylinder.step",
              std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s07o_notch.step", "builtin:flip_prism",
              std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s04o_tetrahedron.step",
              std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s06o_dodecahedron.step"};
  std::printf("| model | medialhex hexes | min / avg SJ | time | Gmsh subdivision hexes | min / avg SJ | time |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& input : inputs) {
    const auto t0 = std::chrono::steady_clock::now();
    app::Options opt;
    opt.check_stride = 1000000;  // the radius check is not part of meshing
    // Finer than the default (diagonal / 25): at the coarsest, Gmsh cannot come down to our count.
    const auto solid = geometry::load_solid(input);
    opt.mesh.size = geometry::build_boundary_model(solid).diagonal / 50;
    const app::Run run = app::run_pipeline(input, opt, {});
    const double ours_s = seconds_since(t0);
    const std::string name = input.rfind("builtin:", 0) == 0 ? input.substr(8) : std::filesystem::path(input).stem().string();
    if (!run.mesh) {
      std::printf("| %s | stops: %s | | | | | |\n", name.c_str(), run.failure->what());
      continue;
    }
    Figures ours = measure(run.mesh->mesh);
    ours.seconds = ours_s;
    const auto brep = std::filesystem::temp_directory_path() / "medialhex-compare.brep";
    geometry::write_brep(run.solid, brep);
    // Gmsh's count does not follow h³ on thin parts: rescale a few times, keep the closest.
    double h = run.mesh->size * 2;
    Figures g;
    auto off = [&](const Figures& f) { return std::abs(std::log(static_cast<double>(f.hexes) / ours.hexes)); };
    for (int i = 0; i < 6; ++i) {
      const Figures t = gmsh_subdivision(brep.string(), h);
      if (t.hexes == 0) break;
      if (g.hexes == 0 || off(t) < off(g)) g = t;
      h *= std::cbrt(static_cast<double>(t.hexes) / static_cast<double>(ours.hexes));
    }
    std::filesystem::remove(brep);
    std::printf("| %s | %zu | %.2f / %.2f | %.1f s | %zu | %.2f / %.2f | %.2f s |\n", name.c_str(), ours.hexes,
                ours.min_sj, ours.avg_sj, ours.seconds, g.hexes, g.min_sj, g.avg_sj, g.seconds);
    std::fflush(stdout);
  }
  return 0;
}
