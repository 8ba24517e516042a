// An output folder that appears whole or not at all: files go to a temporary sibling folder,
// which replaces OUTDIR only when commit() is called.
#pragma once
#include <csignal>
#include <filesystem>

namespace mhx::io {

/// \brief Holds SIGINT, SIGTERM and SIGHUP back while alive: one that arrives is only noted
/// (pending()), so that the code can leave nothing half-written before it takes effect. On
/// destruction the previous handling comes back and a noted signal is raised again, ending the
/// process as it would have. Outside such a scope a signal ends the process at once, which
/// leaves nothing behind while no output folder exists.
class HeldSignals {
 public:
  HeldSignals();
  ~HeldSignals();
  HeldSignals(const HeldSignals&) = delete;
  HeldSignals& operator=(const HeldSignals&) = delete;
  bool pending() const;

 private:
  struct sigaction previous_[3];
};

class OutputDir {
 public:
  /// Creates the temporary folder next to `final_dir`. Throws std::runtime_error.
  explicit OutputDir(std::filesystem::path final_dir);
  /// Removes the temporary folder if commit() was not reached.
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Path of a file inside the temporary folder.
  std::filesystem::path file(const std::string& name) const { return tmp_ / name; }
  /// Moves the temporary folder into place, replacing any previous OUTDIR.
  void commit();

 private:
  std::filesystem::path final_, tmp_;
  bool committed_ = false;
};

}  // namespace mhx::io
