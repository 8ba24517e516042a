#include "io/output_dir.h"

#include <random>
#include <stdexcept>
#include <unistd.h>

namespace mhx::io {

namespace fs = std::filesystem;

namespace {

constexpr int kHeld[3] = {SIGINT, SIGTERM, SIGHUP};
// Signal dispositions belong to the process, so the signal held is too: the one that arrived
// inside a HeldSignals scope, 0 while none did.
volatile std::sig_atomic_t held_signal = 0;

extern "C" void note_signal(int sig) { held_signal = sig; }

/// The hidden sibling ".NAME<tag><pid>" of `dir`.
fs::path sibling(const fs::path& dir, const char* tag) {
  std::string name = ".";
  name += dir.filename().string();
  name += tag;
  name += std::to_string(::getpid());
  return dir.parent_path() / name;
}

}  // namespace

HeldSignals::HeldSignals() {
  held_signal = 0;
  struct sigaction note {};
  note.sa_handler = note_signal;
  sigemptyset(&note.sa_mask);
  for (int i = 0; i < 3; ++i) sigaction(kHeld[i], &note, &previous_[i]);
}

HeldSignals::~HeldSignals() {
  for (int i = 0; i < 3; ++i) sigaction(kHeld[i], &previous_[i], nullptr);
  if (const int sig = held_signal) {
    held_signal = 0;
    std::raise(sig);
  }
}

bool HeldSignals::pending() const { return held_signal != 0; }

OutputDir::OutputDir(fs::path final_dir) : final_(fs::absolute(std::move(final_dir)).lexically_normal()) {
  if (final_.filename().empty()) final_ = final_.parent_path();
  std::error_code ec;
  fs::create_directories(final_.parent_path(), ec);
  if (ec) throw std::runtime_error("cannot create " + final_.parent_path().string() + ": " + ec.message());
  tmp_ = sibling(final_, ".tmp-");
  fs::remove_all(tmp_, ec);
  if (!fs::create_directory(tmp_, ec) || ec) throw std::runtime_error("cannot create " + tmp_.string());
}

OutputDir::~OutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(tmp_, ec);
}

void OutputDir::commit() {
  std::error_code ec;
  if (fs::exists(final_, ec)) {
    if (!fs::is_directory(final_, ec)) throw std::runtime_error(final_.string() + " exists and is not a folder");
    fs::path old = sibling(final_, ".old-");
    fs::rename(final_, old, ec);
    if (ec) throw std::runtime_error("cannot replace " + final_.string() + ": " + ec.message());
    fs::rename(tmp_, final_, ec);
    if (ec) {
      fs::rename(old, final_);
      throw std::runtime_error("cannot move output into " + final_.string() + ": " + ec.message());
    }
    fs::remove_all(old, ec);
  } else {
    fs::rename(tmp_, final_, ec);
    if (ec) throw std::runtime_error("cannot move output into " + final_.string() + ": " + ec.message());
  }
  committed_ = true;
}

}  // namespace mhx::io
