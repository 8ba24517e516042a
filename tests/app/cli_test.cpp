// The medialhex command line: outputs and report keys, bad input (one line, non-zero exit,
// nothing written), determinism of the written files.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <sys/wait.h>
#include <thread>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <unistd.h>

#include "test_support.h"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string out, err;
};

Result run(const std::string& args) {
  // Own files per process and call: CTest runs the test cases of this binary in parallel.
  static int calls = 0;
  const fs::path dir = fs::temp_directory_path() / ("mhx_cli_" + std::to_string(::getpid()) + "_" + std::to_string(calls++));
  fs::create_directories(dir);
  const std::string out = (dir / "stdout").string(), err = (dir / "stderr").string();
  const std::string cmd = std::string(MEDIALHEX_BINARY) + " " + args + " >" + out + " 2>" + err;
  const int status = std::system(cmd.c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream f(p);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  };
  Result r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  fs::remove_all(dir);
  return r;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mhx_cli_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  return d;
}

/// A copy of models/hexme/MODEL.step with the first line that starts with `from` replaced by
/// `to` (dropped if `to` is empty), as NAME.step in the temporary folder; empty if no line does.
fs::path edited_model(const std::string& model, const std::string& from, const std::string& to,
                      const std::string& name) {
  std::istringstream in(slurp(fs::path(MEDIALHEX_MODELS_DIR) / "hexme" / (model + ".step")));
  const fs::path path = fs::temp_directory_path() / (name + ".step");
  std::ofstream out(path);
  bool edited = false;
  for (std::string l; std::getline(in, l);) {
    if (!edited && l.rfind(from, 0) == 0) {
      edited = true;
      if (to.empty()) continue;
      l = to;
    }
    out << l << "\n";
  }
  return edited ? path : fs::path();
}

nlohmann::json without_times(nlohmann::json j) {
  j.erase("time");
  return j;
}

}  // namespace

TEST(Cli, MedialWritesFilesAndReportKeys) {
  const fs::path out = fresh_dir("box");
  const Result r = run("medial builtin:box -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"boundary.vtu", "medial_surfaces.vtu", "medial_edges.vtu", "medial_vertices.vtu",
                        "touching_vectors.vtu", "report.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto rep = nlohmann::json::parse(slurp(out / "report.json"));
  for (const char* k : {"faces", "edges", "vertices", "concave_edges"}) EXPECT_TRUE(rep["boundary"].contains(k)) << k;
  for (const char* k : {"surfaces", "edges", "vertices", "points", "max_radius_error"})
    EXPECT_TRUE(rep["medial"].contains(k)) << k;
  EXPECT_TRUE(rep["time"].contains("medial_s"));
  // The peak memory of a run that loaded OpenCASCADE and CGAL: more than a few MiB, less than
  // the machine.
  EXPECT_GT(rep["time"].value("peak_rss_mb", 0.0), 5.0);
  EXPECT_LT(rep["time"].value("peak_rss_mb", 0.0), 1e5);
  EXPECT_EQ(rep["medial"]["surfaces"], 13);
  EXPECT_EQ(rep["boundary"]["faces"], 6);
  // The VTU files are well-formed enough to carry their declared sizes.
  const std::string vtu = slurp(out / "medial_surfaces.vtu");
  EXPECT_NE(vtu.find("<VTKFile type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(vtu.find("Name=\"radius\""), std::string::npos);
  EXPECT_NE(vtu.find("Name=\"surface_id\""), std::string::npos);
  // Progress was shown.
  EXPECT_NE(r.err.find("[medialhex]"), std::string::npos);
}

TEST(Cli, FieldsWritesFilesAndReportKeys) {
  const fs::path out = fresh_dir("fields_prism");
  const Result r = run("fields builtin:short_prism -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"medial_surfaces.vtu", "frames.vtu", "crosses.vtu", "singularity_lines.vtu",
                        "singular_points.vtu", "report.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto rep = nlohmann::json::parse(slurp(out / "report.json"));
  for (const char* k : {"positive", "negative", "type1", "type2"}) EXPECT_TRUE(rep["singularities"].contains(k)) << k;
  EXPECT_EQ(rep["singularities"]["negative"], 1);
  EXPECT_EQ(rep["singularities"]["positive"], 0);
  EXPECT_LT(rep["crossfield"]["index_defect"].get<double>(), 1e-9);
  for (const char* k : {"frames_s", "crossfield_s", "singularities_s"}) EXPECT_TRUE(rep["time"].contains(k)) << k;
  const std::string crosses = slurp(out / "crosses.vtu");
  for (const char* a : {"Name=\"cross_u\"", "Name=\"cross_v\"", "Name=\"index\""})
    EXPECT_NE(crosses.find(a), std::string::npos) << a;
  const std::string lines = slurp(out / "singularity_lines.vtu");
  for (const char* a : {"Name=\"sign\"", "Name=\"type\""}) EXPECT_NE(lines.find(a), std::string::npos) << a;
  const std::string frames = slurp(out / "frames.vtu");
  for (const char* a : {"Name=\"axis_1\"", "Name=\"axis_2\"", "Name=\"axis_3\""})
    EXPECT_NE(frames.find(a), std::string::npos) << a;
  // Bad input: one line, non-zero, nothing written.
  const fs::path none = fresh_dir("fields_missing");
  const Result bad = run("fields /nonexistent.step -o " + none.string());
  EXPECT_EQ(bad.code, 3);
  EXPECT_EQ(mhx::test::error_lines(bad.err).size(), 1u);
  EXPECT_FALSE(fs::exists(none));
}

TEST(Cli, NetworkWritesFilesAndReportKeys) {
  const fs::path out = fresh_dir("network_plate");
  const Result r = run("network builtin:short_prism:n=5 -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"medial_surfaces.vtu", "crosses.vtu", "singularity_lines.vtu", "network.vtu",
                        "boundary_lines.vtu", "partition_surfaces.vtu", "partition_surfaces.brep", "open_border.vtu",
                        "report.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto rep = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_EQ(rep["network"]["streamlines"].get<int>() >= 5, true);
  EXPECT_EQ(rep["network"]["dangling"], 0);
  EXPECT_EQ(rep["partition"]["surfaces"], 5);  // one per streamline of the positive singularity
  // Its positive point's 5 partition surfaces are all strips: no sheet is one (see PartitionSheets).
  EXPECT_EQ(rep["network"]["sheet_partitions"], 0);
  EXPECT_EQ(rep["partition"]["sheet_surfaces"], 0);
  EXPECT_EQ(rep["partition"]["invalid_faces"], 0);
  EXPECT_GE(rep["partition"]["faces"].get<int>(), 5);
  EXPECT_LE(rep["partition"]["max_boundary_gap"].get<double>(), 1e-3);
  for (const char* k : {"network_s", "partition_s"}) EXPECT_TRUE(rep["time"].contains(k)) << k;
  const std::string net = slurp(out / "network.vtu");
  for (const char* a : {"Name=\"kind\"", "Name=\"sign\"", "Name=\"surface_id\"", "Name=\"end\"", "Name=\"along_edge\""})
    EXPECT_NE(net.find(a), std::string::npos) << a;
  EXPECT_NE(slurp(out / "partition_surfaces.vtu").find("Name=\"surface_id\""), std::string::npos);
  // Bad input: one line, non-zero, nothing written.
  const fs::path none = fresh_dir("network_missing");
  const Result bad = run("network /nonexistent.step -o " + none.string());
  EXPECT_EQ(bad.code, 3);
  EXPECT_EQ(mhx::test::error_lines(bad.err).size(), 1u);
  EXPECT_FALSE(fs::exists(none));
}

TEST(Cli, RunWritesBlocksMeshAndReportKeys) {
  const fs::path out = fresh_dir("run_bracket");
  const Result r = run("run builtin:l_bracket -o " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"medial_surfaces.vtu", "network.vtu", "partition_surfaces.brep", "blocks.step", "blocks.vtu",
                        "mesh.msh", "mesh.vtu", "report.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto rep = nlohmann::json::parse(slurp(out / "report.json"));
  for (const char* k : {"count", "mappable", "swept", "other"}) EXPECT_TRUE(rep["blocks"].contains(k)) << k;
  for (const char* k : {"count", "min_scaled_jacobian", "avg_scaled_jacobian", "inverted", "volume_error",
                        "max_boundary_distance", "nonconformal_faces"})
    EXPECT_TRUE(rep["hex"].contains(k)) << k;
  for (const char* k : {"medial_s", "network_s", "decompose_s", "hexmesh_s", "quality_s"})
    EXPECT_TRUE(rep["time"].contains(k)) << k;
  EXPECT_EQ(rep["blocks"]["count"], 3);
  EXPECT_EQ(rep["hex"]["inverted"], 0);
  // A progress line per stage, and the summary on stdout.
  for (const char* stage : {"medial", "decompose", "hexmesh"}) EXPECT_NE(r.err.find(stage), std::string::npos) << stage;
  EXPECT_NE(r.out.find("hexes"), std::string::npos);
  EXPECT_NE(slurp(out / "mesh.vtu").find("Name=\"scaled_jacobian\""), std::string::npos);
  EXPECT_NE(slurp(out / "blocks.vtu").find("Name=\"kind\""), std::string::npos);
  EXPECT_EQ(slurp(out / "mesh.msh").rfind("$MeshFormat\n4.1", 0), 0u);
  for (const char* k : {"volumes", "surfaces", "curves", "unassigned_quads", "edges_not_followed"})
    EXPECT_TRUE(rep["hex"]["groups"].contains(k)) << k;
  EXPECT_EQ(rep["hex"]["groups"]["surfaces"].size(), rep["boundary"]["faces"].get<size_t>());
  // The summary rounds its figures to 3 digits.
  EXPECT_EQ(r.out.find_first_of('\n'), r.out.size() - 1) << r.out;
  EXPECT_FALSE(std::regex_search(r.out, std::regex("[0-9]\\.[0-9]{4}"))) << r.out;
  // Same input, same mesh; --format for the others, mesh.msh in MSH 2.2 for older readers.
  const fs::path again = fresh_dir("run_bracket_again");
  const Result all = run("run builtin:l_bracket -q --format msh22,inp --format bdf,unv,vtk,su2 -o " + again.string());
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_EQ(slurp(out / "mesh.vtu"), slurp(again / "mesh.vtu"));
  EXPECT_EQ(slurp(again / "mesh.msh").rfind("$MeshFormat\n2.2", 0), 0u);
  for (const char* f : {"mesh.inp", "mesh.bdf", "mesh.unv", "mesh.vtk", "mesh.su2"})
    EXPECT_GT(fs::file_size(again / f), 1000u) << f;
}

// Option values out of range get one plain line naming the option, exit 3, nothing written.
TEST(Cli, OptionsAreCheckedInPlainWords) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--size -1", "--size must be > 0"},       {"--size 0", "--size must be > 0"},
      {"--size nan", "--size must be > 0"},      {"--spacing 7", "--spacing must be between"},
      {"--spacing 0", "--spacing must be between"}, {"--join 3", "--join must be between"},
      {"--check-stride 0", "--check-stride must be"}, {"--max-hexes 0", "--max-hexes must be"},
      {"--format foo", "--format 'foo' is not one of"}, {"--format msh41,msh22", "both write mesh.msh"},
  };
  for (const auto& [args, what] : cases) {
    const fs::path out = fresh_dir("options");
    const Result r = run("run builtin:box -q " + args + " -o " + out.string());
    EXPECT_EQ(r.code, 3) << args << ": " << r.err;
    const auto lines = mhx::test::error_lines(r.err);
    ASSERT_EQ(lines.size(), 1u) << args << ":\n" << r.err;
    EXPECT_NE(lines[0].find(what), std::string::npos) << lines[0];
    EXPECT_LT(lines[0].size(), 160u) << lines[0];
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

// A size that would give more hexes than --max-hexes stops before meshing with the estimate and
// a size that fits; that size does fit.
TEST(Cli, SizeGuardStopsBeforeMeshingAndNamesASizeThatFits) {
  const fs::path out = fresh_dir("guard");
  const Result tiny = run("run builtin:box -q --size 0.01 -o " + out.string());  // 48 million hexes
  EXPECT_EQ(tiny.code, 3) << tiny.err;
  ASSERT_EQ(mhx::test::error_lines(tiny.err).size(), 1u) << tiny.err;
  EXPECT_NE(tiny.err.find("4.8e+07 hexes"), std::string::npos) << tiny.err;
  EXPECT_FALSE(fs::exists(out));
  const Result few = run("run builtin:box -q --max-hexes 500 -o " + out.string());
  EXPECT_EQ(few.code, 3) << few.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(few.err, m, std::regex("--size ([0-9.e+-]+) or more fits"))) << few.err;
  const Result fits = run("run builtin:box -q --max-hexes 500 --size " + m[1].str() + " -o " + out.string());
  ASSERT_EQ(fits.code, 0) << fits.err;
  const auto rep = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_LE(rep["hex"]["count"].get<int>(), 500);
  EXPECT_GT(rep["hex"]["count"].get<int>(), 100);
}

// SIGINT or SIGTERM during a run leave neither OUTDIR nor its temporary sibling, and a previous
// OUTDIR as it was: sent while stages run, and the moment the output starts being written.
TEST(Cli, InterruptsLeaveNoPartialOutput) {
  const fs::path out = fresh_dir("interrupt");
  const std::string staged = "." + out.filename().string() + ".tmp-";
  auto staging = [&] {
    for (const auto& e : fs::directory_iterator(out.parent_path()))
      if (e.path().filename().string().rfind(staged, 0) == 0) return true;
    return false;
  };
  // Runs `run builtin:plate_holes` (a few seconds) and sends `sig` after `delay_ms`, or (-1) as
  // soon as the temporary folder appears; returns the signal the child died of (0: it exited).
  auto interrupted = [&](int sig, int delay_ms) {
    const pid_t child = ::fork();
    if (child == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, 1);
      ::dup2(null, 2);
      ::execl(MEDIALHEX_BINARY, MEDIALHEX_BINARY, "run", "builtin:plate_holes", "--format", "msh41,inp,vtk", "-o",
              out.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    const auto start = std::chrono::steady_clock::now();
    int status = 0;
    while (::waitpid(child, &status, WNOHANG) == 0) {
      const auto ms =
          std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start).count();
      if ((delay_ms >= 0 && ms >= delay_ms) || (delay_ms < 0 && staging())) {
        ::kill(child, sig);
        ::waitpid(child, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return WIFSIGNALED(status) ? WTERMSIG(status) : 0;
  };
  EXPECT_EQ(interrupted(SIGTERM, 300), SIGTERM);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(staging());
  EXPECT_EQ(interrupted(SIGINT, -1), SIGINT);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(staging());
  ASSERT_EQ(run("medial builtin:box -q -o " + out.string()).code, 0);
  const std::string before = slurp(out / "report.json");
  EXPECT_EQ(interrupted(SIGINT, -1), SIGINT);
  EXPECT_EQ(slurp(out / "report.json"), before);
  EXPECT_FALSE(fs::exists(out / "mesh.msh"));
  EXPECT_FALSE(staging());
}

TEST(Cli, VersionNamesTheLibraries) {
  const Result r = run("--version");
  EXPECT_EQ(r.code, 0);
  for (const char* what : {"medialhex ", "OpenCASCADE 7.", "CGAL 5.", "Gmsh 4."})
    EXPECT_NE(r.out.find(what), std::string::npos) << r.out;
}

// Faces named in the STEP file name their groups; faces of one name share a group.
TEST(Cli, NamedStepFacesNameTheirGroups) {
  std::string step = slurp(std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s01o_cube.step");
  for (int k = 0; k < 2; ++k) {
    const auto at = step.find("ADVANCED_FACE(''");
    ASSERT_NE(at, std::string::npos);
    step.replace(at, 16, "ADVANCED_FACE('inlet wall'");
  }
  const fs::path in = fs::temp_directory_path() / ("mhx_named_" + std::to_string(::getpid()) + ".step");
  std::ofstream(in) << step;
  const fs::path out = fresh_dir("named");
  const Result r = run("run " + in.string() + " -q -o " + out.string());
  fs::remove(in);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rep = nlohmann::json::parse(slurp(out / "report.json"));
  const auto& surfaces = rep["hex"]["groups"]["surfaces"];
  ASSERT_EQ(surfaces.size(), 5u);
  int named = 0;
  for (const auto& g : surfaces)
    if (g["name"] == "inlet_wall") {
      ++named;
      EXPECT_EQ(g["faces"].size(), 2u);
    } else {
      EXPECT_EQ(g["name"].get<std::string>().rfind("face_", 0), 0u) << g["name"];
    }
  EXPECT_EQ(named, 1);
  EXPECT_NE(slurp(out / "mesh.msh").find("\"inlet_wall\""), std::string::npos);
}

// A model the medial route cannot decompose yet (HexMe s04o, a tetrahedron: no partition
// surface cuts it), with the fallback routes off: one line naming the stage and the region,
// exit 4, the earlier stages' files kept.
TEST(Cli, RunThatCannotDecomposeSaysWhereAndKeepsEarlierStages) {
  const fs::path out = fresh_dir("run_tet");
  const Result r = run("run " + std::string(MEDIALHEX_MODELS_DIR) + "/hexme/s04o_tetrahedron.step --medial-only -o " +
                       out.string());
  EXPECT_EQ(r.code, 4);
  const auto lines = mhx::test::error_lines(r.err);
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_NE(lines[0].find("decompose"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find("region 0"), std::string::npos) << lines[0];
  for (const char* f : {"medial_surfaces.vtu", "crosses.vtu", "network.vtu", "blocks.vtu", "report.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::exists(out / "mesh.msh"));
  const auto rep = nlohmann::json::parse(slurp(out / "report.json"));
  EXPECT_GE(rep["blocks"]["other"].get<int>(), 1);
  EXPECT_NE(rep["error"].get<std::string>().find("region 0"), std::string::npos);
}

TEST(Cli, ModelsListsEveryBuiltinWithParameters) {
  const Result r = run("models");
  ASSERT_EQ(r.code, 0);
  for (const char* m : {"box", "long_prism", "short_prism", "plate_holes", "half_disc", "disc", "block_hole",
                        "l_bracket", "plate_boss", "disc_boss", "plate_cyl_boss", "flip_prism"})
    EXPECT_NE(r.out.find(std::string("builtin:") + m), std::string::npos) << m;
  EXPECT_NE(r.out.find("lx=6"), std::string::npos);
}

TEST(Cli, BadInputIsOneLineNonZeroAndWritesNothing) {
  const std::string own = "mhx_" + std::to_string(::getpid());
  const fs::path empty = fs::temp_directory_path() / (own + "_empty.step");
  const fs::path garbage = fs::temp_directory_path() / (own + "_garbage.step");
  std::ofstream(empty).close();
  std::ofstream(garbage) << "ISO-10303-21;\nnonsense\n";
  const std::string models = MEDIALHEX_MODELS_DIR;
  // Damaged STEP files, each a shipped model with one line edited, on which OpenCASCADE crashed
  // or ran out of memory: a line's vector deleted (a missing reference), an oriented edge made
  // its own edge (a reference cycle), a component's shape given to the assembly (an assembly
  // that contains itself), a vertex moved far off its edges (healed by a huge tolerance).
  const fs::path missing = edited_model("s04o_tetrahedron", "#88 = VECTOR(", "", own + "_missing");
  const fs::path cycle = edited_model("s01o_cube", "#20 = ORIENTED_EDGE('',*,*,#21,.T.);",
                                      "#20 = ORIENTED_EDGE('',*,*,#20,.T.);", own + "_cycle");
  const fs::path nested = edited_model("s09o_bridge", "#2750 = PRODUCT_DEFINITION_SHAPE('','',#2751);",
                                       "#2750 = PRODUCT_DEFINITION_SHAPE('','',#5);", own + "_nested");
  const fs::path far = edited_model("s11o_cube_cyl", "#203=CARTESIAN_POINT('',(7.5,12.5,15.));",
                                    "#203=CARTESIAN_POINT('',(7.5,1.25E+07,15.));", own + "_far");
  for (const auto& p : {missing, cycle, nested, far}) ASSERT_FALSE(p.empty());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"/no/such/file.step", "file not found"},
      {empty.string(), "empty"},
      {garbage.string(), "STEP"},
      {missing.string(), "damaged STEP file: Unresolved Reference"},
      {cycle.string(), "entity #20 refers back to itself"},
      {nested.string(), "assembly usage"},
      {far.string(), "faces do not meet"},
      {models + "/bad/open_shell.step", "open shell"},
      {models + "/bad/two_solids.step", "2 solids"},
      {models + "/bad/one_face.step", "no solid"},
      {"builtin:nosuch", "unknown built-in model"},
      {"builtin:box:lx=0", "positive"},
      {"builtin:box:wrong=1", "no parameter"},
      {models + "/hexme/s17o_sphere.step", "degenerate"},
  };
  for (const auto& [input, what] : cases) {
    const fs::path out = fresh_dir("bad");
    const Result r = run("medial " + input + " -o " + out.string());
    EXPECT_NE(r.code, 0) << input;
    const auto lines = mhx::test::error_lines(r.err);
    ASSERT_EQ(lines.size(), 1u) << input << ":\n" << r.err;
    EXPECT_NE(lines[0].find(input), std::string::npos) << lines[0];
    EXPECT_NE(lines[0].find(what), std::string::npos) << lines[0];
    EXPECT_FALSE(fs::exists(out)) << input;
    // No temporary folder left beside it either.
    const std::string staged = out.filename().string() + ".tmp";
    for (const auto& e : fs::directory_iterator(out.parent_path()))
      EXPECT_EQ(e.path().filename().string().find(staged), std::string::npos);
  }
  fs::remove(empty);
  fs::remove(garbage);
  for (const auto& p : {missing, cycle, nested, far}) fs::remove(p);
}

TEST(Cli, FailedRunKeepsThePreviousOutput) {
  const fs::path out = fresh_dir("keep");
  ASSERT_EQ(run("medial builtin:box -q -o " + out.string()).code, 0);
  const std::string before = slurp(out / "report.json");
  EXPECT_NE(run("medial builtin:nosuch -q -o " + out.string()).code, 0);
  EXPECT_EQ(slurp(out / "report.json"), before);
}

TEST(Cli, SameInputGivesSameFiles) {
  const fs::path a = fresh_dir("det_a"), b = fresh_dir("det_b");
  ASSERT_EQ(run("medial builtin:plate_boss -q -o " + a.string()).code, 0);
  ASSERT_EQ(run("medial builtin:plate_boss -q -o " + b.string()).code, 0);
  for (const char* f : {"boundary.vtu", "medial_surfaces.vtu", "medial_edges.vtu", "medial_vertices.vtu",
                        "touching_vectors.vtu"})
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
  EXPECT_EQ(without_times(nlohmann::json::parse(slurp(a / "report.json"))),
            without_times(nlohmann::json::parse(slurp(b / "report.json"))));
  // Stages 3–4 run on two threads; their files do not depend on the scheduling.
  const fs::path c = fresh_dir("det_c"), d = fresh_dir("det_d");
  ASSERT_EQ(run("fields builtin:half_disc -q -o " + c.string()).code, 0);
  ASSERT_EQ(run("fields builtin:half_disc -q -o " + d.string()).code, 0);
  for (const char* f : {"frames.vtu", "crosses.vtu", "singularity_lines.vtu", "singular_points.vtu"})
    EXPECT_EQ(slurp(c / f), slurp(d / f)) << f;
  EXPECT_EQ(without_times(nlohmann::json::parse(slurp(c / "report.json"))),
            without_times(nlohmann::json::parse(slurp(d / "report.json"))));
  // Stages 5–6 likewise.
  const fs::path e = fresh_dir("det_e"), f = fresh_dir("det_f");
  ASSERT_EQ(run("network builtin:half_disc -q -o " + e.string()).code, 0);
  ASSERT_EQ(run("network builtin:half_disc -q -o " + f.string()).code, 0);
  for (const char* n : {"network.vtu", "boundary_lines.vtu", "partition_surfaces.vtu"})
    EXPECT_EQ(slurp(e / n), slurp(f / n)) << n;
}

TEST(Cli, UsageErrorsExitNonZero) {
  EXPECT_NE(run("").code, 0);
  EXPECT_NE(run("medial").code, 0);
  EXPECT_NE(run("medial builtin:box").code, 0);  // no -o
  EXPECT_NE(run("medial builtin:box -o /tmp/x --spacing 7").code, 0);
}
