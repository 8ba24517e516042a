// The medial object (stage 2 output): medial surfaces as triangle meshes, medial edges as
// polylines, medial vertices; every medial point with its radius and touching vectors.
#pragma once
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "core/ids.h"

namespace mhx::medial {

using Vec3 = Eigen::Vector3d;

/// \brief One contact of a medial ball with the boundary.
struct Touch {
  EntityRef entity;  ///< the boundary face, edge or vertex the ball touches
  Vec3 vector;       ///< from the medial point to the contact point; length = radius
};

/// \brief A point of the medial object: centre of a maximal inscribed ball.
struct MedialPoint {
  Vec3 position = Vec3::Zero();
  double radius = 0;              ///< ball radius (model units)
  std::vector<Touch> touches;     ///< one per touched entity, sorted by entity
};

/// \brief What generates a part of the medial object: a face, a concave edge, or a concave
/// corner vertex.
struct Generator {
  EntityKind kind = EntityKind::Face;
  std::vector<std::int32_t> members;   ///< face ids (kind Face), or the one edge / vertex id
};

/// \brief A medial surface (sheet): the centres of balls touching two generators.
struct MedialSurface {
  std::array<GeneratorId, 2> generators{};      ///< its two generators
  std::vector<int> points;                      ///< #V indices into MedialObject::points
  std::vector<std::array<int, 3>> triangles;    ///< #T triangles, indices into `points` (local)
  std::vector<EntityRef> boundary_entities;     ///< faces/edges/vertices its balls touch, sorted
  std::vector<MedialEdgeId> edges;              ///< medial edges on its border
  double area = 0;
  bool remeshed = false;  ///< a clean constrained-Delaunay mesh (else the Voronoi-facet fans)
};

/// \brief A medial edge (seam): centres of balls touching three or more generators.
struct MedialEdge {
  std::vector<GeneratorId> generators;          ///< sorted (≥ 3)
  std::vector<int> polyline;                    ///< ordered indices into MedialObject::points
  std::array<MedialVertexId, 2> ends;           ///< medial vertex at each end (invalid: ends on the boundary)
  std::vector<MedialSurfaceId> surfaces;        ///< sheets meeting along it
  double length = 0;
};

/// \brief A medial vertex (junction): a ball touching four or more generators.
struct MedialVertex {
  int point = -1;                               ///< index into MedialObject::points
  std::vector<GeneratorId> generators;          ///< sorted (≥ 4)
  std::vector<MedialEdgeId> edges;              ///< medial edges ending here
};

/// \brief A place where the medial object is degenerate (finite contact with one curved face).
struct Degeneracy {
  FaceId face;          ///< the face the balls touch along a curve or a patch
  Vec3 example;         ///< one such ball centre
  int count = 0;        ///< how many Voronoi vertices showed it
};

/// \brief Wall time of each step of the medial stage, seconds, summed over its passes.
struct MedialTimes {
  double sampling = 0;   ///< boundary samples
  double delaunay = 0;   ///< 3D Delaunay triangulation of the samples
  double refine = 0;     ///< exact refinement of the candidate Voronoi vertices
  double topology = 0;   ///< Voronoi facets, medial vertices, edges and fan sheets
  double remesh = 0;     ///< footprint maps: clean sheet meshes
  double manifold = 0;   ///< making every sheet an oriented manifold
};

struct MedialObject {
  std::vector<Generator> generators;
  std::vector<MedialPoint> points;
  std::vector<MedialSurface> surfaces;
  std::vector<MedialEdge> edges;
  std::vector<MedialVertex> vertices;
  std::vector<Degeneracy> degeneracies;         ///< empty when the medial object is generic
  double spacing = 0;                           ///< boundary sample spacing used (model units)
  int samples = 0;                              ///< number of boundary samples
  /// Footprint-mesh vertices of the re-meshed sheets whose ball was not found (no root of the
  /// growth, or a closer generator than the one it was labelled with): the triangles around
  /// each are left out, a notch in the sheet.
  int failed_lifts = 0;
  int lifted_points = 0;                        ///< footprint-mesh vertices lifted onto re-meshed sheets
  /// Voronoi facets between a generator and one in its closure whose balls touch both at one
  /// foot (a concave edge and the corner at its end): no sheet, left out.
  int same_contact_facets = 0;
  /// Faces whose footprint could not be triangulated, with why (their sheets keep the
  /// Voronoi-facet fans).
  struct UnmeshedFootprint {
    FaceId face;
    std::string reason;
  };
  std::vector<UnmeshedFootprint> unmeshed_footprints;
  MedialTimes times;                            ///< not part of the result: differs run to run
};

}  // namespace mhx::medial
