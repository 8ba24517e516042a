// VTK XML files of stages 5–6: the line network, boundary lines, partition surfaces.
#pragma once
#include <filesystem>

#include "io/vtu.h"
#include "network/singularities.h"
#include "network/streamlines.h"
#include "partition/partition.h"

namespace mhx::io {

/// Singularity lines and streamline pieces as polylines; cell data kind (0 singularity line,
/// 1 streamline), type (1 or 2 for singularity lines, 0 for streamlines), sign (+1 positive,
/// −1 negative: of the singularity, or of the one a streamline comes from), surface_id (the
/// medial surface it lies on, −1 if none), end (streamlines: 0 open, 1 boundary, 2
/// singularity, 3 streamline, 4 medial edge), partition (partition surface id, −1 if none).
Grid network_grid(const network::Singularities& sing, const network::LineNetwork& net);
/// Boundary lines as polylines; cell data partition, generator, streamline (−1 for
/// singularity lines), singularity.
Grid boundary_lines_grid(const partition::Partition& part);
/// Partition surfaces as triangles; cell data surface_id (partition id), singularity.
Grid partition_surfaces_grid(const partition::Partition& part);
/// The partition surfaces' open border (strip borders that end inside the solid) as line
/// segments; cell data surface_id, on_medial_line (1: a strip's medial-line side, 0: its end).
Grid open_border_grid(const partition::Partition& part);

/// Writes network.vtu, boundary_lines.vtu, partition_surfaces.vtu and open_border.vtu into `dir`.
void write_network_files(const std::filesystem::path& dir, const network::Singularities& sing,
                         const network::LineNetwork& net, const partition::Partition& part,
                         const geometry::Normalisation& to_model);

}  // namespace mhx::io
