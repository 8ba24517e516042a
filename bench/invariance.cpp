// Does the result depend on the model's units, placement, or how its faces are stored? For each
// model, `medialhex run` on the model as given and on copies of it scaled by 1e-3 and 1e3, moved
// by 1e4 times its diagonal, turned by 0.7 rad about (1, 2, 3), and with every face stored as a
// B-spline (each copy written to a BREP file and read back, as a user's file would be). Prints one
// Markdown table: per model and copy the route, blocks, hexes and min / avg scaled Jacobian, and
// why the run failed, or why its first route did when a later one meshed.
//   invariance [--copies NAME,NAME...] MODEL...   (files or builtin:NAME specs; copies: given,
//   x1e-3, x1e3, x1024, moved, turned, bsplines; default all). With MHX_KEEP set, the copies'
//   BREP files stay in the temporary folder, to be run or looked at.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/pipeline.h"
#include "core/error.h"
#include "geometry/geometry.h"

using namespace mhx;

namespace {

struct Copy {
  std::string name;
  geometry::Transform transform;
};

std::vector<Copy> copies(double diagonal) {
  geometry::Transform small, large, binary, far, turned, bsplines;
  binary.scale = 1024;
  small.scale = 1e-3;
  large.scale = 1e3;
  far.shift = Eigen::Vector3d(1, -0.7, 0.4).normalized() * 1e4 * diagonal;
  turned.axis = Eigen::Vector3d(1, 2, 3).normalized();
  turned.angle = 0.7;
  bsplines.bsplines = true;
  return {{"given", {}}, {"x1e-3", small}, {"x1e3", large}, {"x1024", binary}, {"moved", far}, {"turned", turned}, {"bsplines", bsplines}};
}

std::string row(const std::string& model, const std::string& copy, const app::Run& run) {
  const auto& r = run.report;
  char line[512];
  if (run.failure || !r.contains("hex")) {
    std::snprintf(line, sizeof line, "| %s | %s | %s | | | | %s |", model.c_str(), copy.c_str(),
                  r.value("route", std::string("-")).c_str(), run.failure ? run.failure->what() : "no mesh");
  } else {
    const auto& h = r.at("hex");
    // Meshed by a later route: why the first one failed.
    const std::string why = run.routes.empty() || run.routes.front().outcome != app::RouteOutcome::Failed
                                ? std::string()
                                : run.routes.front().name + ": " + run.routes.front().reason.substr(0, 160);
    std::snprintf(line, sizeof line, "| %s | %s | %s | %d | %d | %.4f | %.4f | %s |", model.c_str(), copy.c_str(),
                  r.at("route").get<std::string>().c_str(), r.at("blocks").at("count").get<int>(),
                  h.at("count").get<int>(), h.at("min_scaled_jacobian").get<double>(),
                  h.at("avg_scaled_jacobian").get<double>(), why.c_str());
  }
  return line;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("medialhex_invariance_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::printf("| model | copy | route | blocks | hexes | min SJ | avg SJ | failure |\n");
  std::printf("|---|---|---|---:|---:|---:|---:|---|\n");
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string model = argv[i];
    if (model == "--copies" && i + 1 < argc) {
      only = "," + std::string(argv[++i]) + ",";
      continue;
    }
    const std::string name = fs::path(model.rfind("builtin:", 0) == 0 ? model.substr(8) : model).stem().string();
    try {
      const geometry::Solid solid = geometry::load_solid(model);
      const double diagonal = geometry::build_boundary_model(solid).diagonal;
      for (const Copy& c : copies(diagonal)) {
        if (!only.empty() && only.find("," + c.name + ",") == std::string::npos) continue;
        const fs::path path = dir / (name + "_" + c.name + ".brep");
        geometry::write_brep(geometry::transformed(solid, c.transform), path);
        app::Run run;
        try {
          run = app::run_pipeline(path.string(), app::Options(), Context());
        } catch (const std::exception& e) {
          run.report["route"] = "-";
          run.failure = StageError("-", e.what());
        }
        std::printf("%s\n", row(name, c.name, run).c_str());
        std::fflush(stdout);
      }
    } catch (const std::exception& e) {
      std::printf("| %s | | | | | | | %s |\n", name.c_str(), e.what());
    }
  }
  if (!std::getenv("MHX_KEEP")) fs::remove_all(dir);
  return 0;
}
