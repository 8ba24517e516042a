// Internal: Gmsh's global state for one meshing call, and its last error. Includes Gmsh;
// only hexmesh/ .cpp files may include this.
#pragma once
#include <gmsh.h>

#include <string>

namespace mhx::hexmesh {

/// Gmsh's global state for the lifetime of one meshing call (one at a time in a process).
struct GmshSession {
  GmshSession() {
    gmsh::initialize(0, nullptr, false);
    gmsh::option::setNumber("General.Terminal", 0);
    gmsh::model::add("medialhex");
  }
  ~GmshSession() { gmsh::finalize(); }
  GmshSession(const GmshSession&) = delete;
  GmshSession& operator=(const GmshSession&) = delete;
};

/// Gmsh's last error message, or a generic one.
inline std::string last_gmsh_error() {
  std::string e;
  try {
    gmsh::logger::getLastError(e);
  } catch (...) {
  }
  return e.empty() ? "Gmsh failed" : e;
}

}  // namespace mhx::hexmesh
