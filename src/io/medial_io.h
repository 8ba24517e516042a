// VTK XML files of the boundary model and the medial object.
#pragma once
#include <filesystem>

#include "geometry/boundary_model.h"
#include "io/vtu.h"
#include "medial/medial_object.h"

namespace mhx::io {

/// Boundary triangulation; cell data face_id, face_type (SurfaceType as int).
Grid boundary_grid(const geometry::BoundaryModel& model);
/// Medial surfaces as triangles; point data radius; cell data surface_id, generator_a/b
/// (generator indices: faces first, in face-id order, then concave edges, then corners).
Grid medial_surfaces_grid(const medial::MedialObject& mo);
/// Medial edges as polylines; point data radius; cell data edge_id, touching (generator count).
Grid medial_edges_grid(const medial::MedialObject& mo);
/// Medial vertices; point data radius; cell data vertex_id, touching (generator count).
Grid medial_vertices_grid(const medial::MedialObject& mo);
/// Touching vectors as segments from medial point to contact; cell data entity_kind
/// (0 face, 1 edge, 2 vertex), entity_id, length.
Grid touching_vectors_grid(const medial::MedialObject& mo);

/// Writes boundary.vtu, medial_surfaces.vtu, medial_edges.vtu, medial_vertices.vtu and
/// touching_vectors.vtu into `dir`.
/// Points and lengths in model units by `to_model` (as every write_*_files).
void write_medial_files(const std::filesystem::path& dir, const geometry::BoundaryModel& model,
                        const medial::MedialObject& mo, const geometry::Normalisation& to_model);

}  // namespace mhx::io
