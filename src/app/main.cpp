// medialhex: block decomposition and hex meshing from direction fields on the medial object.
// The CLI reads as the list of stages; each subcommand runs the pipeline up to its stage.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <map>

#include "app/pipeline.h"
#include "core/error.h"
#include "geometry/builtin_models.h"

namespace {

/// Progress lines on stderr, one per step and every 10 %.
mhx::Context make_context(bool quiet) {
  mhx::Context ctx;
  if (quiet) return ctx;
  auto last_step = std::make_shared<std::string>();
  auto last_tenth = std::make_shared<int>(-1);
  ctx.progress = [last_step, last_tenth](std::string_view step, double f) {
    const int tenth = static_cast<int>(f * 10);
    if (step == *last_step && tenth == *last_tenth) return;
    if (step != *last_step) *last_tenth = -1;
    if (step == *last_step && tenth <= *last_tenth) return;
    *last_step = std::string(step);
    *last_tenth = tenth;
    std::fprintf(stderr, "[medialhex] %.*s %d%%\n", static_cast<int>(step.size()), step.data(), tenth * 10);
  };
  ctx.log = [](std::string_view line) {
    std::fprintf(stderr, "[medialhex] %.*s\n", static_cast<int>(line.size()), line.data());
  };
  return ctx;
}

void list_models() {
  for (const auto& m : mhx::geometry::builtin_models()) {
    std::cout << "builtin:" << m.name << "  " << m.description << "\n";
    for (const auto& p : m.params) std::cout << "    " << p.key << "=" << p.default_value << "  " << p.help << "\n";
  }
}

/// The options every stage command takes: input, output folder, sampling, checks, quiet.
void add_medial_options(CLI::App* cmd, std::string& input, std::string& outdir, mhx::app::Options& opts,
                        bool& quiet) {
  cmd->add_option("input", input, "STEP/IGES/BREP file or builtin:NAME[:k=v,...]")->required();
  cmd->add_option("-o,--output", outdir, "output folder (replaced whole at the end)")->required();
  cmd->add_option("--spacing", opts.medial.spacing, "boundary sample spacing / diagonal")
      ->check(CLI::Range(1e-4, 0.5))
      ->capture_default_str();
  cmd->add_option("--seed", opts.medial.seed, "sampling seed")->capture_default_str();
  cmd->add_option("--check-stride", opts.check_stride, "check every n-th medial point exactly")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", quiet, "no progress output");
}

void add_join_option(CLI::App* cmd, mhx::network::NetworkParams& params) {
  cmd->add_option("--join", params.join_distance, "join streamlines closer than this x radius")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
}

/// `run`'s own options: mesh size, format, mesher, fallbacks.
void add_mesh_options(CLI::App* cmd, mhx::app::Options& opts, bool& medial_only) {
  cmd->add_option("--size", opts.mesh.size, "target hex size, model units (0: the diagonal / 25)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--msh-version", opts.mesh.msh_version, "mesh.msh format: 4.1 or 2.2")
      ->check(CLI::IsMember({4.1, 2.2}))
      ->capture_default_str();
  const std::map<std::string, mhx::hexmesh::Mesher> meshers{{"structured", mhx::hexmesh::Mesher::Structured},
                                                            {"gmsh", mhx::hexmesh::Mesher::Gmsh}};
  cmd->add_option("--mesher", opts.mesh.mesher,
                  "structured (default: logical cubes) or gmsh (Gmsh transfinite, six-face blocks only)")
      ->transform(CLI::CheckedTransformer(meshers, CLI::ignore_case));
  cmd->add_flag("--medial-only", medial_only,
                "no fallback routes (sweep, corner blocks): stop where the medial route's blocks stop");
}

void print_medial_summary(const nlohmann::json& report, const std::string& outdir) {
  const auto& m = report["medial"];
  std::cout << "medial object: " << m["surfaces"] << " surfaces, " << m["edges"] << " edges, " << m["vertices"]
            << " vertices, " << m["points"] << " points; max radius error " << m["max_radius_error"]
            << " of the diagonal; " << report["time"]["medial_s"] << " s -> " << outdir << "\n";
}

void print_fields_summary(const nlohmann::json& report, const std::string& outdir) {
  const auto& sg = report["singularities"];
  std::cout << "singularities: " << sg["positive"] << " positive, " << sg["negative"] << " negative ("
            << sg["type1"] << " Type-1, " << sg["type2"] << " Type-2); cross-field index defect "
            << report["crossfield"]["index_defect"] << " -> " << outdir << "\n";
}

void print_network_summary(const nlohmann::json& report, const std::string& outdir) {
  const auto& n = report["network"];
  const auto& p = report["partition"];
  std::cout << "line network: " << report["singularities"]["positive"] << " positive, "
            << report["singularities"]["negative"] << " negative singularities; " << n["streamlines"]
            << " streamline pieces (" << n["dangling"] << " dangling); " << p["surfaces"]
            << " partition surfaces, boundary gap " << p["max_boundary_gap"] << " of the diagonal -> " << outdir
            << "\n";
}

void print_run_summary(const nlohmann::json& report, const std::string& outdir) {
  const auto& b = report["blocks"];
  const auto& h = report["hex"];
  double total = 0;
  for (const auto& [k, v] : report["time"].items())
    if (v.is_number()) total += v.get<double>();
  std::cout << "blocks: " << b["count"] << " (" << b["mappable"] << " mappable, " << b["swept"] << " swept, "
            << b["other"] << " other); hexes: " << h["count"] << ", scaled Jacobian min "
            << h["min_scaled_jacobian"] << " avg " << h["avg_scaled_jacobian"] << ", " << h["inverted"]
            << " inverted, volume error " << h["volume_error"] << "; " << total << " s -> " << outdir << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"medialhex: hex-meshing block decompositions from direction fields on the medial object"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "medialhex 0.1.0");
  std::string input, outdir;
  bool quiet = false, medial_only = false;

  mhx::app::Options opts;  // one subcommand runs: they share it
  auto* models = app.add_subcommand("models", "list the built-in models and their parameters");
  auto* medial = app.add_subcommand("medial", "stages 1-2: boundary model and medial object");
  add_medial_options(medial, input, outdir, opts, quiet);
  auto* fields = app.add_subcommand("fields", "stages 1-4: medial object, frames, cross fields, singularity lines");
  add_medial_options(fields, input, outdir, opts, quiet);
  auto* network = app.add_subcommand(
      "network", "stages 1-6: up to the line network, boundary lines and partition surfaces");
  add_medial_options(network, input, outdir, opts, quiet);
  add_join_option(network, opts.network);
  auto* run = app.add_subcommand(
      "run", "stages 1-7: the whole pipeline, up to the block decomposition and the hex mesh");
  add_medial_options(run, input, outdir, opts, quiet);
  add_join_option(run, opts.network);
  add_mesh_options(run, opts, medial_only);

  try {
    app.parse(argc, argv);
    if (medial_only) opts.sweep_fallback = opts.corner_fallback = false;
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    const auto ctx = make_context(quiet);
    if (*models) list_models();
    if (*medial) print_medial_summary(mhx::app::medial_command(input, outdir, opts, ctx), outdir);
    if (*fields) print_fields_summary(mhx::app::fields_command(input, outdir, opts, ctx), outdir);
    if (*network) print_network_summary(mhx::app::network_command(input, outdir, opts, ctx), outdir);
    if (*run) print_run_summary(mhx::app::run_command(input, outdir, opts, ctx), outdir);
    return 0;
  } catch (const mhx::InputError& e) {
    std::cerr << "medialhex: error: " << e.what() << "\n";
    return 3;
  } catch (const mhx::StageError& e) {
    std::cerr << "medialhex: error: " << input << ": " << e.what() << "\n";
    return 4;
  } catch (const std::exception& e) {
    std::cerr << "medialhex: internal error: " << e.what() << "\n";
    return 5;
  }
}
