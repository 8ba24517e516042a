// `medialhex medial` on seeded mutations of shipped STEP files: every mutant ends with exit 0, 3
// or 4 (never 5, never a signal, never a hang), within a time limit, and leaves OUTDIR whole
// (report.json) or absent, with no temporary sibling. A failure prints the model, mutation kind
// and seed, and keeps the mutant in the temporary folder so that it can be rerun by hand.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "test_support.h"

namespace fs = std::filesystem;

namespace {

// Small models, so that a mutant that is still a valid solid meshes in seconds: planar ones
// (most mutants reach the medial stage), curved ones (pcurves, seams, other translators) and an
// assembly (the product structure the transfer walks).
const char* const kModels[] = {"s01o_cube",        "s03o_pentagon",      "s04o_tetrahedron", "s07o_notch",
                               "s05o_cube_sphere", "s10o_cyl_cutsphere", "s11o_cube_cyl",    "s12o_cube_rounded_1",
                               "s16o_torus",       "s09o_bridge"};
constexpr int kMutantsPerModel = 28;  // 4 per kind; MHX_FUZZ_PER_MODEL=N runs N instead (a longer soak)
constexpr size_t kParallel = 2;       // the machine's cores
constexpr double kTimeLimitS = 60;    // per run; a mutant that takes longer is a hang
const char* const kSpacing = "0.1";   // coarse: a valid mutant's medial object stays cheap

enum class Kind { ByteFlip, Truncate, DropLines, DupLines, SwapIds, SwapNumbers, ScaleNumber };
constexpr int kKinds = 7;

const char* to_string(Kind k) {
  switch (k) {
    case Kind::ByteFlip: return "byte-flip";
    case Kind::Truncate: return "truncate";
    case Kind::DropLines: return "drop-lines";
    case Kind::DupLines: return "dup-lines";
    case Kind::SwapIds: return "swap-ids";
    case Kind::SwapNumbers: return "swap-numbers";
    case Kind::ScaleNumber: return "scale-number";
  }
  return "?";
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Draws come from the raw std::mt19937 stream (not from <random>'s distributions, whose
// algorithms differ between standard libraries), so that a seed names the same mutant everywhere.
size_t below(std::mt19937& rng, size_t n) { return n == 0 ? 0 : rng() % n; }

/// A model's first seed, from its name (FNV-1a): a mutant's seed does not depend on the list.
uint32_t name_seed(const std::string& name) {
  uint32_t h = 2166136261u;
  for (unsigned char c : name) h = (h ^ c) * 16777619u;
  return h;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream is(text);
  for (std::string l; std::getline(is, l);) lines.push_back(l + "\n");
  return lines;
}

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l;
  return s;
}

/// A token of the DATA section: an entity reference (#N after '=') or a real number.
struct Token {
  size_t begin, end;
};

/// References (`#N` that are not an entity's own name) and real literals after "DATA;".
void find_tokens(const std::string& text, std::vector<Token>& ids, std::vector<Token>& reals) {
  const size_t data = text.find("DATA;");
  if (data == std::string::npos) return;
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  for (size_t i = data + 5; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\'') {  // skip string literals: their text is not geometry
      const size_t close = text.find('\'', i + 1);
      if (close == std::string::npos) return;
      i = close;
    } else if (c == '#') {
      size_t j = i + 1;
      while (j < text.size() && digit(text[j])) ++j;
      size_t k = j;
      while (k < text.size() && text[k] == ' ') ++k;
      if (j > i + 1 && (k == text.size() || text[k] != '=')) ids.push_back({i, j});
      i = j - 1;
    } else if ((digit(c) || c == '-') && (text[i - 1] == '(' || text[i - 1] == ',' || text[i - 1] == ' ')) {
      size_t j = i + (c == '-');
      while (j < text.size() &&
             (digit(text[j]) || text[j] == '.' || text[j] == 'E' || text[j] == '-' || text[j] == '+'))
        ++j;
      if (text.substr(i, j - i).find('.') != std::string::npos) reals.push_back({i, j});
      i = j - 1;
    }
  }
}

/// `text` with the tokens `a` and `b` (a before b, not overlapping) exchanged.
std::string swapped(const std::string& text, Token a, Token b) {
  if (a.begin > b.begin) std::swap(a, b);
  return text.substr(0, a.begin) + text.substr(b.begin, b.end - b.begin) + text.substr(a.end, b.begin - a.end) +
         text.substr(a.begin, a.end - a.begin) + text.substr(b.end);
}

/// Two tokens of different text exchanged (the first such pair of up to 100 draws).
std::string swap_two(const std::string& text, const std::vector<Token>& tokens, std::mt19937& rng) {
  auto token = [&](const Token& t) { return text.substr(t.begin, t.end - t.begin); };
  for (int draw = 0; draw < 100 && tokens.size() >= 2; ++draw) {
    const size_t a = below(rng, tokens.size());
    size_t b = below(rng, tokens.size() - 1);
    b += b >= a;
    if (token(tokens[a]) != token(tokens[b])) return swapped(text, tokens[a], tokens[b]);
  }
  return text;
}

/// One real number scaled by 10^k (k in -12..12), set to zero or negated.
std::string scale_one(const std::string& text, const std::vector<Token>& reals, std::mt19937& rng) {
  if (reals.empty()) return text;
  const Token t = reals[below(rng, reals.size())];
  const double v = std::strtod(text.substr(t.begin, t.end - t.begin).c_str(), nullptr);
  const size_t how = below(rng, 27);
  const double w = how == 25 ? 0.0 : how == 26 ? -v : v * std::pow(10.0, static_cast<int>(how) - 12);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12E", w);
  return text.substr(0, t.begin) + buf + text.substr(t.end);
}

std::string mutate(const std::string& text, Kind kind, uint32_t seed) {
  std::mt19937 rng(seed);
  std::string s = text;
  std::vector<std::string> lines = split_lines(text);
  std::vector<Token> ids, reals;
  find_tokens(text, ids, reals);
  switch (kind) {
    case Kind::ByteFlip:
      for (size_t n = 1 + below(rng, 8); n > 0; --n) s[below(rng, s.size())] = static_cast<char>(rng() & 0xff);
      return s;
    case Kind::Truncate: return s.substr(0, below(rng, s.size()));
    case Kind::DropLines:
      for (size_t n = 1 + below(rng, 3); n > 0 && !lines.empty(); --n)
        lines.erase(lines.begin() + below(rng, lines.size()));
      return join(lines);
    case Kind::DupLines:
      for (size_t n = 1 + below(rng, 3); n > 0; --n) {
        const std::string copy = lines[below(rng, lines.size())];
        lines.insert(lines.begin() + below(rng, lines.size() + 1), copy);
      }
      return join(lines);
    case Kind::SwapIds: return swap_two(text, ids, rng);
    case Kind::SwapNumbers: return swap_two(text, reals, rng);
    case Kind::ScaleNumber: return scale_one(text, reals, rng);
  }
  return s;
}

struct Mutant {
  std::string model;
  Kind kind;
  uint32_t seed;
  fs::path dir;  // holds input.step, out/ (OUTDIR), stdout, stderr
};

struct Outcome {
  bool timed_out = false;
  bool signalled = false;
  int code = -1;  // exit code, or the signal number
  double seconds = 0;
};

/// Starts `medialhex medial` on the mutant in its own process group, output into its folder.
pid_t spawn(const Mutant& m) {
  const std::string input = (m.dir / "input.step").string(), outdir = (m.dir / "out").string();
  const std::vector<std::string> args = {MEDIALHEX_BINARY, "medial", input, "-o", outdir, "--spacing", kSpacing};
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string out = (m.dir / "stdout").string(), err = (m.dir / "stderr").string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) ::_exit(126);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Runs every mutant, `kParallel` at a time, killing any that passes the time limit.
std::vector<Outcome> run_all(const std::vector<Mutant>& mutants) {
  using Clock = std::chrono::steady_clock;
  std::vector<Outcome> outcomes(mutants.size());
  std::map<pid_t, std::pair<size_t, Clock::time_point>> running;
  size_t next = 0;
  while (next < mutants.size() || !running.empty()) {
    while (next < mutants.size() && running.size() < kParallel) {
      const pid_t pid = spawn(mutants[next]);
      if (pid < 0) {
        ADD_FAILURE() << "fork failed: " << std::strerror(errno);
        return outcomes;
      }
      running[pid] = {next++, Clock::now()};
    }
    for (auto it = running.begin(); it != running.end();) {
      const auto [index, start] = it->second;
      Outcome& o = outcomes[index];
      o.seconds = std::chrono::duration<double>(Clock::now() - start).count();
      int status = 0;
      pid_t done = ::waitpid(it->first, &status, WNOHANG);
      if (done == 0 && o.seconds > kTimeLimitS) {
        ::kill(-it->first, SIGKILL);
        ::kill(it->first, SIGKILL);
        done = ::waitpid(it->first, &status, 0);
        o.timed_out = true;
      }
      if (done == 0) {
        ++it;
        continue;
      }
      o.signalled = WIFSIGNALED(status);
      o.code = o.signalled ? WTERMSIG(status) : WEXITSTATUS(status);
      it = running.erase(it);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return outcomes;
}

std::string last_progress_line(const std::string& err) {
  std::string last;
  std::istringstream is(err);
  for (std::string l; std::getline(is, l);)
    if (l.rfind("[medialhex]", 0) == 0) last = l;
  return last;
}

/// What is wrong with a finished run, or "" if nothing.
std::string problem(const Mutant& m, const Outcome& o) {
  if (o.timed_out) return "timed out after " + std::to_string(static_cast<int>(kTimeLimitS)) + " s";
  if (o.signalled) return std::string("killed by signal ") + std::to_string(o.code) + " (" + ::strsignal(o.code) + ")";
  if (o.code != 0 && o.code != 3 && o.code != 4) return "exit code " + std::to_string(o.code);
  for (const auto& e : fs::directory_iterator(m.dir))
    if (e.path().filename().string().rfind(".out.", 0) == 0) return "left " + e.path().filename().string();
  const fs::path out = m.dir / "out";
  const auto errors = mhx::test::error_lines(slurp(m.dir / "stderr"));
  if (o.code != 0) {
    if (fs::exists(out)) return "exit code " + std::to_string(o.code) + " but OUTDIR exists";
    if (errors.size() != 1) return std::to_string(errors.size()) + " error lines, expected one";
    if (errors[0].rfind("medialhex: error: ", 0) != 0) return "error line without 'medialhex: error: '";
    return "";
  }
  if (!fs::exists(out / "report.json")) return "exit code 0 but no OUTDIR/report.json";
  const auto report = nlohmann::json::parse(slurp(out / "report.json"), nullptr, false);
  if (report.is_discarded() || !report.contains("medial")) return "exit code 0 but report.json is incomplete";
  if (!errors.empty()) return "exit code 0 with an error line";
  return "";
}

}  // namespace

TEST(Fuzz, MedialOnMutatedStepFilesFailsCleanlyOrSucceeds) {
  // MHX_FUZZ_KEEP=1 keeps every mutant and its output, not only the failing ones.
  const bool keep = std::getenv("MHX_FUZZ_KEEP") != nullptr;
  const char* soak = std::getenv("MHX_FUZZ_PER_MODEL");
  const int per_model = soak ? std::max(1, std::atoi(soak)) : kMutantsPerModel;
  const fs::path base = fs::temp_directory_path() / ("mhx_fuzz_" + std::to_string(::getpid()));
  fs::remove_all(base);
  std::vector<Mutant> mutants;
  for (size_t mi = 0; mi < std::size(kModels); ++mi) {
    const std::string text = slurp(fs::path(MEDIALHEX_MODELS_DIR) / "hexme" / (std::string(kModels[mi]) + ".step"));
    ASSERT_GT(text.size(), 1000u) << kModels[mi];
    for (int i = 0; i < per_model; ++i) {
      const uint32_t seed = name_seed(kModels[mi]) + static_cast<uint32_t>(i);
      Mutant m{kModels[mi], static_cast<Kind>(i % kKinds), seed,
               base / (std::string(kModels[mi]) + "_" + to_string(static_cast<Kind>(i % kKinds)) + "_" +
                       std::to_string(seed))};
      fs::create_directories(m.dir);
      const std::string mutant = mutate(text, m.kind, m.seed);
      EXPECT_TRUE(mutant != text) << m.model << " " << to_string(m.kind) << " seed " << m.seed << " changed nothing";
      std::ofstream(m.dir / "input.step", std::ios::binary) << mutant;
      mutants.push_back(m);
    }
  }
  ASSERT_GE(mutants.size(), std::min<size_t>(100, std::size(kModels) * per_model));

  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Outcome> outcomes = run_all(mutants);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  std::map<std::string, int> tally;  // "kind:exit" -> count
  std::map<int, int> codes;
  double slowest = 0;
  for (size_t i = 0; i < mutants.size(); ++i) {
    const Mutant& m = mutants[i];
    const Outcome& o = outcomes[i];
    slowest = std::max(slowest, o.seconds);
    if (!o.timed_out && !o.signalled) ++codes[o.code];
    const std::string end = o.timed_out ? "timeout" : o.signalled ? "signal" : std::to_string(o.code);
    ++tally[std::string(to_string(m.kind)) + ":" + end];
    const std::string why = problem(m, o);
    if (why.empty()) {
      if (!keep) fs::remove_all(m.dir);
      continue;
    }
    const std::string err = slurp(m.dir / "stderr");
    const auto errors = mhx::test::error_lines(err);
    ADD_FAILURE() << m.model << " kind " << to_string(m.kind) << " seed " << m.seed << ": " << why << " (" << o.seconds
                  << " s)\n  first error line: " << (errors.empty() ? "(none)" : errors[0])
                  << "\n  last progress line: " << last_progress_line(err) << "\n  reproduce: " << MEDIALHEX_BINARY
                  << " medial " << (m.dir / "input.step").string() << " -o /tmp/out --spacing " << kSpacing;
  }
  std::ostringstream summary;
  for (const auto& [k, n] : tally) summary << " " << k << "=" << n;
  std::printf("fuzz: %zu mutants in %.1f s (slowest %.1f s):%s\n", mutants.size(), total, slowest,
              summary.str().c_str());
  // The mutations reach both outcomes a clean run can have: some mutants are still solids
  // medialhex meshes, some are rejected as bad input.
  EXPECT_GT(codes[0], 0);
  EXPECT_GT(codes[3], 0);
  if (!HasFailure() && !keep) fs::remove_all(base);
}
