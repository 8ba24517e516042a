// Stage 7 outputs: the blocks (triangulated boundaries, cell data block id and kind) and the hex
// mesh (cell data scaled Jacobian and block id) as VTK XML.
#pragma once
#include <filesystem>

#include "decompose/decompose.h"
#include "hexmesh/hex_mesh.h"
#include "io/vtu.h"

namespace mhx::io {

Grid blocks_grid(const decompose::Decomposition& blocks);
Grid hex_mesh_grid(const hexmesh::HexMesh& mesh);

/// \brief blocks.vtu and blocks.step into `dir`.
void write_block_files(const std::filesystem::path& dir, const decompose::Decomposition& blocks,
                       const geometry::Normalisation& to_model);

}  // namespace mhx::io
