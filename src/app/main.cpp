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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"medialhex: hex-meshing block decompositions from direction fields on the medial object"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "medialhex 0.1.0");

  auto* models = app.add_subcommand("models", "list the built-in models and their parameters");

  mhx::app::MedialOptions medial_opts;
  std::string input, outdir;
  bool quiet = false;
  auto* medial = app.add_subcommand("medial", "stages 1-2: boundary model and medial object");
  medial->add_option("input", input, "STEP/IGES/BREP file or builtin:NAME[:k=v,...]")->required();
  medial->add_option("-o,--output", outdir, "output folder (replaced whole at the end)")->required();
  medial->add_option("--spacing", medial_opts.medial.spacing, "boundary sample spacing / diagonal")
      ->check(CLI::Range(1e-4, 0.5))
      ->capture_default_str();
  medial->add_option("--seed", medial_opts.medial.seed, "sampling seed")->capture_default_str();
  medial->add_option("--check-stride", medial_opts.check_stride, "check every n-th medial point exactly")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  medial->add_flag("-q,--quiet", quiet, "no progress output");

  mhx::app::FieldsOptions fields_opts;
  auto* fields = app.add_subcommand("fields", "stages 1-4: medial object, frames, cross fields, singularity lines");
  fields->add_option("input", input, "STEP/IGES/BREP file or builtin:NAME[:k=v,...]")->required();
  fields->add_option("-o,--output", outdir, "output folder (replaced whole at the end)")->required();
  fields->add_option("--spacing", fields_opts.medial.medial.spacing, "boundary sample spacing / diagonal")
      ->check(CLI::Range(1e-4, 0.5))
      ->capture_default_str();
  fields->add_option("--seed", fields_opts.medial.medial.seed, "sampling seed")->capture_default_str();
  fields->add_option("--check-stride", fields_opts.medial.check_stride, "check every n-th medial point exactly")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  fields->add_flag("-q,--quiet", quiet, "no progress output");

  mhx::app::NetworkOptions network_opts;
  auto* network = app.add_subcommand(
      "network", "stages 1-6: up to the line network, boundary lines and partition surfaces");
  network->add_option("input", input, "STEP/IGES/BREP file or builtin:NAME[:k=v,...]")->required();
  network->add_option("-o,--output", outdir, "output folder (replaced whole at the end)")->required();
  network->add_option("--spacing", network_opts.fields.medial.medial.spacing, "boundary sample spacing / diagonal")
      ->check(CLI::Range(1e-4, 0.5))
      ->capture_default_str();
  network->add_option("--seed", network_opts.fields.medial.medial.seed, "sampling seed")->capture_default_str();
  network->add_option("--check-stride", network_opts.fields.medial.check_stride, "check every n-th medial point exactly")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  network->add_option("--join", network_opts.network.join_distance, "join streamlines closer than this x radius")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  network->add_flag("-q,--quiet", quiet, "no progress output");

  mhx::app::RunOptions run_opts;
  auto* run = app.add_subcommand(
      "run", "stages 1-7: the whole pipeline, up to the block decomposition and the hex mesh");
  run->add_option("input", input, "STEP/IGES/BREP file or builtin:NAME[:k=v,...]")->required();
  run->add_option("-o,--output", outdir, "output folder (replaced whole at the end)")->required();
  run->add_option("--size", run_opts.mesh.size, "target hex size, model units (0: the diagonal / 25)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  run->add_option("--msh-version", run_opts.mesh.msh_version, "mesh.msh format: 4.1 or 2.2")
      ->check(CLI::IsMember({4.1, 2.2}))
      ->capture_default_str();
  std::map<std::string, mhx::hexmesh::Mesher> meshers{{"structured", mhx::hexmesh::Mesher::Structured},
                                                      {"gmsh", mhx::hexmesh::Mesher::Gmsh}};
  run->add_option("--mesher", run_opts.mesh.mesher,
                  "structured (default: logical cubes) or gmsh (Gmsh transfinite, six-face blocks only)")
      ->transform(CLI::CheckedTransformer(meshers, CLI::ignore_case));
  run->add_option("--spacing", run_opts.network.fields.medial.medial.spacing, "boundary sample spacing / diagonal")
      ->check(CLI::Range(1e-4, 0.5))
      ->capture_default_str();
  run->add_option("--seed", run_opts.network.fields.medial.medial.seed, "sampling seed")->capture_default_str();
  run->add_option("--check-stride", run_opts.network.fields.medial.check_stride, "check every n-th medial point exactly")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  run->add_option("--join", run_opts.network.network.join_distance, "join streamlines closer than this x radius")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  bool medial_only = false;
  run->add_flag("--medial-only", medial_only,
                "no fallback routes (sweep, corner blocks): stop where the medial route's blocks stop");
  run->add_flag("-q,--quiet", quiet, "no progress output");

  try {
    app.parse(argc, argv);
    if (medial_only) run_opts.sweep_fallback = run_opts.corner_fallback = false;
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*models) {
      list_models();
      return 0;
    }
    if (*medial) {
      const auto ctx = make_context(quiet);
      const auto report = mhx::app::medial_command(input, outdir, medial_opts, ctx);
      const auto& m = report["medial"];
      std::cout << "medial object: " << m["surfaces"] << " surfaces, " << m["edges"] << " edges, " << m["vertices"]
                << " vertices, " << m["points"] << " points; max radius error " << m["max_radius_error"]
                << " of the diagonal; " << report["time"]["medial_s"] << " s -> " << outdir << "\n";
      return 0;
    }
    if (*fields) {
      const auto ctx = make_context(quiet);
      const auto report = mhx::app::fields_command(input, outdir, fields_opts, ctx);
      const auto& sg = report["singularities"];
      std::cout << "singularities: " << sg["positive"] << " positive, " << sg["negative"] << " negative ("
                << sg["type1"] << " Type-1, " << sg["type2"] << " Type-2); cross-field index defect "
                << report["crossfield"]["index_defect"] << " -> " << outdir << "\n";
      return 0;
    }
    if (*network) {
      const auto ctx = make_context(quiet);
      const auto report = mhx::app::network_command(input, outdir, network_opts, ctx);
      const auto& n = report["network"];
      const auto& p = report["partition"];
      std::cout << "line network: " << report["singularities"]["positive"] << " positive, "
                << report["singularities"]["negative"] << " negative singularities; " << n["streamlines"]
                << " streamline pieces (" << n["dangling"] << " dangling); " << p["surfaces"]
                << " partition surfaces, boundary gap " << p["max_boundary_gap"] << " of the diagonal -> " << outdir
                << "\n";
      return 0;
    }
    if (*run) {
      const auto ctx = make_context(quiet);
      const auto report = mhx::app::run_command(input, outdir, run_opts, ctx);
      const auto& b = report["blocks"];
      const auto& h = report["hex"];
      double total = 0;
      for (const auto& [k, v] : report["time"].items())
        if (v.is_number()) total += v.get<double>();
      std::cout << "blocks: " << b["count"] << " (" << b["mappable"] << " mappable, " << b["swept"] << " swept, "
                << b["other"] << " other); hexes: " << h["count"] << ", scaled Jacobian min "
                << h["min_scaled_jacobian"] << " avg " << h["avg_scaled_jacobian"] << ", " << h["inverted"]
                << " inverted, volume error " << h["volume_error"] << "; " << total << " s -> " << outdir << "\n";
      return 0;
    }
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
  return 0;
}
