// An output folder that appears whole or not at all: files go to a temporary sibling folder,
// which replaces OUTDIR only when commit() is called.
#pragma once
#include <filesystem>

namespace mhx::io {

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
