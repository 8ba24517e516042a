#include <sys/resource.h>

#include <filesystem>
#include <fstream>

#include "app/pipeline.h"
#include "core/error.h"
#include "hexmesh/export.h"
#include "io/fields_io.h"
#include "io/hex_io.h"
#include "io/medial_io.h"
#include "io/network_io.h"
#include "io/output_dir.h"

namespace mhx::app {

namespace {

/// The process's peak resident memory so far, in MiB (Linux reports ru_maxrss in KiB).
double peak_rss_mb() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

/// Writes the files (`write(dir)`) and report.json into `outdir`, whole or not at all: an
/// interrupt while writing leaves nothing (the temporary folder goes, then the signal acts).
template <class Write>
void write_output(const std::string& outdir, const nlohmann::json& report, const Context& ctx, Write write) {
  try {
    const io::HeldSignals held;
    io::OutputDir out(outdir);
    ctx.report("write", 0);
    write(out.file(""));
    nlohmann::json full = report;
    full["time"]["peak_rss_mb"] = peak_rss_mb();
    std::ofstream(out.file("report.json")) << full.dump(2) << "\n";
    if (held.pending()) return;
    out.commit();
  } catch (const std::runtime_error& e) {
    throw StageError("output", e.what());
  }
}

}  // namespace

nlohmann::json medial_command(const std::string& input, const std::string& outdir, const Options& options,
                              const Context& ctx) {
  const Run run = run_medial(input, options, ctx);
  const auto& to_model = run.solid.normalisation;
  const nlohmann::json report = report_in_model_units(run.report, to_model);
  write_output(outdir, report, ctx,
               [&](const std::filesystem::path& dir) { io::write_medial_files(dir, run.boundary, run.medial, to_model); });
  return report;
}

nlohmann::json fields_command(const std::string& input, const std::string& outdir, const Options& options,
                              const Context& ctx) {
  const Run run = run_fields(input, options, ctx);
  const auto& to_model = run.solid.normalisation;
  const nlohmann::json report = report_in_model_units(run.report, to_model);
  write_output(outdir, report, ctx, [&](const std::filesystem::path& dir) {
    io::write_medial_files(dir, run.boundary, run.medial, to_model);
    io::write_fields_files(dir, run.medial, run.frames, run.crossfield, run.singularities, to_model);
  });
  return report;
}

nlohmann::json network_command(const std::string& input, const std::string& outdir, const Options& options,
                               const Context& ctx) {
  const Run run = run_network(input, options, ctx);
    const auto& to_model = run.solid.normalisation;
  const nlohmann::json report = report_in_model_units(run.report, to_model);
  write_output(outdir, report, ctx, [&](const std::filesystem::path& dir) {
    io::write_medial_files(dir, run.boundary, run.medial, to_model);
    io::write_fields_files(dir, run.medial, run.frames, run.crossfield, run.singularities, to_model);
    io::write_network_files(dir, run.singularities, run.network, run.partition, to_model);
    run.partition_faces.write_brep(dir / "partition_surfaces.brep", to_model);
  });
  return report;
}

nlohmann::json run_command(const std::string& input, const std::string& outdir, const Options& options,
                           const Context& ctx) {
  const Run run = run_pipeline(input, options, ctx);
    const auto& to_model = run.solid.normalisation;
  const nlohmann::json report = report_in_model_units(run.report, to_model);
  write_output(outdir, report, ctx, [&](const std::filesystem::path& dir) {
    io::write_medial_files(dir, run.boundary, run.medial, to_model);
    if (run.medial_route) {
      io::write_fields_files(dir, run.medial, run.frames, run.crossfield, run.singularities, to_model);
      io::write_network_files(dir, run.singularities, run.network, run.partition, to_model);
      run.partition_faces.write_brep(dir / "partition_surfaces.brep", to_model);
    }
    if (!run.blocks.blocks.empty()) io::write_block_files(dir, run.blocks, to_model);
    if (run.mesh) {
      io::write_vtu(dir / "mesh.vtu", io::hex_mesh_grid(run.mesh->mesh), to_model);
      hexmesh::write_mesh_files(dir, run.mesh->mesh, run.groups, options.formats, to_model);
    }
  });
  if (run.failure) throw *run.failure;
  return report;
}

}  // namespace mhx::app
