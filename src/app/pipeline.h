// The pipeline as a library: each stage function adds its stage's result to a Run and its
// statistics to the Run's report; each command runs the stages up to its own and writes their
// outputs into a folder, whole or not at all. The stages work on the solid normalised
// (geometry::normalised): a Run's data and report are in its units, the written files in the
// model's.
#pragma once
#include <nlohmann/json.hpp>
#include <string>

#include "app/run.h"
#include "core/context.h"

namespace mhx::app {

/// \brief Runs `f`, a stage's work: a failure other than InputError and StageError (an exception a
/// library threw: CGAL's checks, OpenCASCADE's, Gmsh's; memory running out) becomes
/// StageError(stage, what it said), so that bad geometry ends in exit 4, never in exit 5 or a
/// signal.
template <class F>
decltype(auto) in_stage(const std::string& stage, F&& f) {
  try {
    return f();
  } catch (const InputError&) {
    throw;
  } catch (const StageError&) {
    throw;
  } catch (...) {
    throw StageError(stage, geometry::library_failure_message(std::current_exception()));
  }
}

/// \brief Stages 1–2 on `input` (a file or `builtin:…`): boundary model and medial object.
/// Throws InputError / StageError (also for a degenerate medial object, unless
/// `options.keep_degenerate`).
Run run_medial(const std::string& input, const Options& options, const Context& ctx);

/// \brief Stages 3–4 on a run through stage 2: frames, cross fields, singularity lines.
void add_fields(Run& run, const Options& options, const Context& ctx);

/// \brief Stages 5–6 on a run through stage 4: line network, boundary lines, partition surfaces.
void add_network(Run& run, const Options& options, const Context& ctx);

/// \brief Stage 7 on a run through stage 6 (or through stage 2, when the medial object is
/// degenerate at cylinders): the routes, the blocks and the hex mesh. A failure (no route
/// gives a mesh, or the mesh has inverted hexes) does not throw: it is kept in `run.failure`
/// and the report's `error`.
void add_blocks(Run& run, const Options& options, const Context& ctx);

/// \brief Stages 1–4 on `input`.
Run run_fields(const std::string& input, const Options& options, const Context& ctx);
/// \brief Stages 1–6 on `input`.
Run run_network(const std::string& input, const Options& options, const Context& ctx);
/// \brief Stages 1–7 on `input`; a medial object degenerate at cylinders skips stages 3–6.
Run run_pipeline(const std::string& input, const Options& options, const Context& ctx);
/// \brief Stages 1–7 on a solid already loaded (a copy transformed in memory, whose digits no
/// file has rounded: tests of invariance).
Run run_pipeline(const geometry::Solid& solid, const Options& options, const Context& ctx);

/// \brief `report` (a Run's, whose lengths are those of the normalised solid) with its lengths,
/// areas, volumes and positions mapped to model units by `to_model`; the commands write this.
nlohmann::json report_in_model_units(nlohmann::json report, const geometry::Normalisation& to_model);

/// \brief `medialhex medial`: stages 1–2, then their VTK files and report.json in `outdir`.
nlohmann::json medial_command(const std::string& input, const std::string& outdir, const Options& options,
                              const Context& ctx);
/// \brief `medialhex fields`: stages 1–4, then the files of stages 1–4 and report.json.
nlohmann::json fields_command(const std::string& input, const std::string& outdir, const Options& options,
                              const Context& ctx);
/// \brief `medialhex network`: stages 1–6, then the files of stages 1–6 and report.json.
nlohmann::json network_command(const std::string& input, const std::string& outdir, const Options& options,
                               const Context& ctx);
/// \brief `medialhex run`: stages 1–7, then every stage's files, blocks.step/.vtu, mesh.msh/.vtu
/// and report.json. When stage 7 stopped, writes what the earlier stages made and then throws
/// its StageError.
nlohmann::json run_command(const std::string& input, const std::string& outdir, const Options& options,
                           const Context& ctx);

}  // namespace mhx::app
