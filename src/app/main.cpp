// medialhex: block decomposition and hex meshing from direction fields on the medial object.
// The CLI reads as the list of stages; each subcommand runs the pipeline up to its stage.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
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
  cmd->add_option("--spacing", opts.medial.spacing, "boundary sample spacing / diagonal, in [1e-4, 0.5]")
      ->capture_default_str();
  cmd->add_option("--seed", opts.medial.seed, "sampling seed")->capture_default_str();
  cmd->add_option("--check-stride", opts.check_stride, "check every n-th medial point exactly")->capture_default_str();
  cmd->add_flag("-q,--quiet", quiet, "no progress output");
}

void add_join_option(CLI::App* cmd, mhx::network::NetworkParams& params) {
  cmd->add_option("--join", params.join_distance, "join streamlines closer than this x radius, in [0, 2]")
      ->capture_default_str();
}

/// `run`'s own options: mesh size and limit, formats, mesher, fallbacks.
void add_mesh_options(CLI::App* cmd, mhx::app::Options& opts, std::vector<std::string>& formats, bool& medial_only) {
  cmd->add_option("--size", opts.mesh.size, "target hex size, model units (default: the equivalent diagonal / 25)");
  cmd->add_option("--max-hexes", opts.mesh.max_hexes, "stop before meshing when the mesh would have more hexes")
      ->capture_default_str();
  std::string names;
  for (const auto f : mhx::hexmesh::all_formats()) names += std::string(names.empty() ? "" : ", ") + to_string(f);
  cmd->add_option("--format", formats, "mesh file formats besides mesh.vtu, repeatable: " + names + " (default msh41)")
      ->delimiter(',');
  const std::map<std::string, mhx::hexmesh::Mesher> meshers{{"structured", mhx::hexmesh::Mesher::Structured},
                                                            {"gmsh", mhx::hexmesh::Mesher::Gmsh}};
  cmd->add_option("--mesher", opts.mesh.mesher,
                  "structured (default: logical cubes) or gmsh (Gmsh transfinite, six-face blocks only)")
      ->transform(CLI::CheckedTransformer(meshers, CLI::ignore_case));
  cmd->add_flag("--medial-only", medial_only,
                "no fallback routes (sweep, corner blocks): stop where the medial route's blocks stop");
}

/// The options' values checked, in plain words: throws InputError naming the option.
void check_options(const CLI::App& cmd, mhx::app::Options& opts, const std::vector<std::string>& formats) {
  using mhx::InputError;
  auto given = [&](const char* name) { return cmd.get_option_no_throw(name) && cmd.count(name) > 0; };
  const double spacing = opts.medial.spacing;
  if (!(spacing >= 1e-4 && spacing <= 0.5))
    throw InputError("--spacing must be between 1e-4 and 0.5 (of the diagonal)");
  if (opts.check_stride < 1) throw InputError("--check-stride must be 1 or more");
  const double join = opts.network.join_distance;
  if (!(join >= 0 && join <= 2)) throw InputError("--join must be between 0 and 2 (times the radius)");
  if (given("--size") && !(opts.mesh.size > 0 && std::isfinite(opts.mesh.size)))
    throw InputError("--size must be > 0 (model units; without it, the equivalent diagonal / 25)");
  if (given("--max-hexes") && opts.mesh.max_hexes < 1) throw InputError("--max-hexes must be 1 or more");
  if (!given("--format")) return;
  opts.formats.clear();
  for (const auto& name : formats) {
    const auto f = mhx::hexmesh::format_from_string(name);
    if (!f) throw InputError("--format '" + name + "' is not one of msh41, msh22, inp, bdf, unv, vtk, su2");
    if (std::find(opts.formats.begin(), opts.formats.end(), *f) == opts.formats.end()) opts.formats.push_back(*f);
  }
  using mhx::hexmesh::MeshFormat;
  if (std::count(opts.formats.begin(), opts.formats.end(), MeshFormat::Msh41) &&
      std::count(opts.formats.begin(), opts.formats.end(), MeshFormat::Msh22))
    throw InputError("--format msh41 and msh22 both write mesh.msh: give one of them");
}

/// A report value for the summary line: numbers to 3 significant digits.
std::string num(const nlohmann::json& v) {
  if (!v.is_number_float()) return v.dump();
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v.get<double>());
  return text;
}

void print_medial_summary(const nlohmann::json& report, const std::string& outdir) {
  const auto& m = report["medial"];
  std::cout << "medial object: " << num(m["surfaces"]) << " surfaces, " << num(m["edges"]) << " edges, "
            << num(m["vertices"]) << " vertices, " << num(m["points"]) << " points; max radius error "
            << num(m["max_radius_error"]) << " of the diagonal; " << num(report["time"]["medial_s"]) << " s -> "
            << outdir << "\n";
}

void print_fields_summary(const nlohmann::json& report, const std::string& outdir) {
  const auto& sg = report["singularities"];
  std::cout << "singularities: " << num(sg["positive"]) << " positive, " << num(sg["negative"]) << " negative ("
            << num(sg["type1"]) << " Type-1, " << num(sg["type2"]) << " Type-2); cross-field index defect "
            << num(report["crossfield"]["index_defect"]) << " -> " << outdir << "\n";
}

void print_network_summary(const nlohmann::json& report, const std::string& outdir) {
  const auto& n = report["network"];
  const auto& p = report["partition"];
  std::cout << "line network: " << num(report["singularities"]["positive"]) << " positive, "
            << num(report["singularities"]["negative"]) << " negative singularities; " << num(n["streamlines"])
            << " streamline pieces (" << num(n["dangling"]) << " dangling); " << num(p["surfaces"])
            << " partition surfaces, boundary gap " << num(p["max_boundary_gap"]) << " of the diagonal -> " << outdir
            << "\n";
}

void print_run_summary(const nlohmann::json& report, const std::string& outdir) {
  const auto& b = report["blocks"];
  const auto& h = report["hex"];
  double total = 0;
  for (const auto& [k, v] : report["time"].items())
    if (v.is_number()) total += v.get<double>();
  std::cout << "blocks: " << num(b["count"]) << " (" << num(b["mappable"]) << " mappable, " << num(b["swept"])
            << " swept, " << num(b["other"]) << " other); hexes: " << num(h["count"]) << ", scaled Jacobian min "
            << num(h["min_scaled_jacobian"]) << " avg " << num(h["avg_scaled_jacobian"]) << ", " << num(h["inverted"])
            << " inverted, volume error " << num(h["volume_error"]) << "; " << num(total) << " s -> " << outdir << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"medialhex: hex-meshing block decompositions from direction fields on the medial object"};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] {
    return "medialhex " MEDIALHEX_VERSION "\nbuilt with OpenCASCADE " + mhx::geometry::occ_version() + ", CGAL " +
           mhx::medial::cgal_version() + "; running Gmsh " + mhx::hexmesh::gmsh_version();
  });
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
  std::vector<std::string> formats;
  add_mesh_options(run, opts, formats, medial_only);

  try {
    app.parse(argc, argv);
    if (medial_only) opts.sweep_fallback = opts.corner_fallback = false;
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    for (const auto* cmd : {medial, fields, network, run})
      if (*cmd) check_options(*cmd, opts, formats);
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
