// VTK XML files of stages 3–4: frames, cross fields and singularity lines.
#pragma once
#include <filesystem>

#include "crossfield/cross_field.h"
#include "frames/medial_frames.h"
#include "io/vtu.h"
#include "medial/medial_object.h"
#include "network/singularities.h"

namespace mhx::io {

/// Frames as points (medial-edge, medial-vertex and sheet-border points); point data axis_1,
/// axis_2, axis_3 (unit vectors), level (0 faces, 1 edges, 2 vertices kept in the fit).
Grid frames_grid(const medial::MedialObject& mo, const frames::FrameSet& fs);
/// Medial surfaces with their crosses; point data cross_u, cross_v (two tangent unit vectors,
/// the others are their negatives), fixed (1 on the border); cell data surface_id, index
/// (singularity index in quarter turns).
Grid crosses_grid(const medial::MedialObject& mo, const crossfield::CrossField& cf);
/// Singularity lines as polylines; cell data type (1 or 2), sign (+1 positive, −1 negative),
/// index (quarter turns), surface_id, edge_id (−1 if none).
Grid singularity_lines_grid(const network::Singularities& sing);
/// Singular points: Type-2 lines' points on their surface and Type-1 lines' first points;
/// cell data as singularity_lines_grid.
Grid singular_points_grid(const network::Singularities& sing);

/// Writes frames.vtu, crosses.vtu, singularity_lines.vtu and singular_points.vtu into `dir`.
void write_fields_files(const std::filesystem::path& dir, const medial::MedialObject& mo, const frames::FrameSet& fs,
                        const crossfield::CrossField& cf, const network::Singularities& sing,
                        const geometry::Normalisation& to_model);

}  // namespace mhx::io
