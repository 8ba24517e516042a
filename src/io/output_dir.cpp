#include "io/output_dir.h"

#include <random>
#include <stdexcept>
#include <unistd.h>

namespace mhx::io {

namespace fs = std::filesystem;

OutputDir::OutputDir(fs::path final_dir) : final_(fs::absolute(std::move(final_dir)).lexically_normal()) {
  if (final_.filename().empty()) final_ = final_.parent_path();
  std::error_code ec;
  fs::create_directories(final_.parent_path(), ec);
  if (ec) throw std::runtime_error("cannot create " + final_.parent_path().string() + ": " + ec.message());
  tmp_ = final_.parent_path() / ("." + final_.filename().string() + ".tmp-" + std::to_string(::getpid()));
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
    fs::path old = final_.parent_path() / ("." + final_.filename().string() + ".old-" + std::to_string(::getpid()));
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
