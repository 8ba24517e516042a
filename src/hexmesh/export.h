// Stage 7 output for solvers: the hex mesh and its groups (hexmesh/groups.h) written by Gmsh's
// writers in the formats solvers read. Gmsh's state is global: one writer at a time in a process.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "geometry/normalisation.h"
#include "hexmesh/groups.h"
#include "hexmesh/hex_mesh.h"

namespace mhx::hexmesh {

enum class MeshFormat : std::uint8_t {
  Msh41,  ///< Gmsh MSH 4.1 (mesh.msh)
  Msh22,  ///< Gmsh MSH 2.2 (mesh.msh), for older readers
  Inp,    ///< Abaqus input (mesh.inp)
  Bdf,    ///< Nastran bulk data (mesh.bdf)
  Unv,    ///< I-deas universal (mesh.unv)
  Vtk,    ///< legacy VTK (mesh.vtk)
  Su2,    ///< SU2 native (mesh.su2)
};

/// \brief Every format, in the order above.
const std::vector<MeshFormat>& all_formats();
/// \brief The format's name on the command line: msh41, msh22, inp, bdf, unv, vtk, su2.
const char* to_string(MeshFormat f);
std::optional<MeshFormat> format_from_string(const std::string& name);
/// \brief The file a format is written to (mesh.msh, mesh.inp, ...).
std::string file_name(MeshFormat f);

/// \brief The version of the Gmsh library medialhex runs with.
std::string gmsh_version();

/// \brief Writes `mesh` with `groups` into `dir`, one file per format of `formats` (file_name):
/// a physical volume per block (k+1, `block_k`) and one for the solid (blocks+1, `solid`), a
/// physical surface per surface group and a physical curve per curve group (k+1 for the k-th),
/// with their quads and lines. MSH 2.2 repeats an element once per group it is in, so there
/// the `solid` group is left out: it is the union of the blocks. Throws StageError("output",
/// ...) when Gmsh fails.
/// Node coordinates are mapped to model units by `to_model`.
void write_mesh_files(const std::filesystem::path& dir, const HexMesh& mesh, const MeshGroups& groups,
                      const std::vector<MeshFormat>& formats, const geometry::Normalisation& to_model = {});

}  // namespace mhx::hexmesh
