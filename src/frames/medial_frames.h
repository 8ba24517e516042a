// Stage 3: frames on the medial object's seams and junctions, fitted to the touching vectors
// (paper §4, eq. 1–2). Touches of boundary edges and vertices use their parent faces' normals,
// and the fit keeps only the most constrained touches (vertex > edge > face), as the paper allows.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "frames/sh_frame.h"
#include "geometry/geometry.h"
#include "medial/medial_object.h"

namespace mhx::frames {

/// \brief A frame fitted to one medial point's touching vectors.
struct PointFrame {
  int point = -1;                              ///< index into MedialObject::points
  SH9 sh = SH9::Zero();                        ///< the frame (unit norm, on the frame orbit)
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< its three axes as columns
  /// Which touches the fit kept: 0 faces, 1 boundary edges, 2 boundary vertices.
  int level = 0;
  /// The directions fitted span a plane (two of them are not collinear), so the frame is fixed;
  /// false when they all lie on one line (a ball touching two parallel faces only), where the
  /// rotation about that line is arbitrary.
  bool determined = false;
};

/// \brief Frames on every point of every medial edge and vertex, and on every boundary vertex
/// of every medial surface mesh (where the cross fields take their boundary values).
struct FrameSet {
  std::vector<PointFrame> frames;
  std::vector<int> frame_of_point;             ///< #points: index into `frames`, or -1
};

/// \brief The directions a point's touches stand for: a face touch its touching vector (or the
/// inward face normal where the radius is 0), an edge or vertex touch its parent faces' inward
/// normals at the contact. `level` says which kind of touch was kept (see PointFrame::level).
std::vector<std::vector<Eigen::Vector3d>> touch_directions(const medial::MedialPoint& p,
                                                           const geometry::BoundaryModel& model,
                                                           const geometry::ExactGeometry& exact, int* level = nullptr);

/// \brief Eq. (1)–(2) on one medial point: a frame per kept touch (fitted against the others'
/// directions, or to its parent normals), then their average projected to a frame.
PointFrame fit_point_frame(const medial::MedialObject& mo, int point, const geometry::BoundaryModel& model,
                           const geometry::ExactGeometry& exact);

/// \brief Frames on all seam, junction and sheet-border points, on `threads` worker threads
/// (the result does not depend on their number).
FrameSet fit_medial_frames(const medial::MedialObject& mo, const geometry::BoundaryModel& model,
                           const geometry::ExactGeometry& exact, int threads = 2);

}  // namespace mhx::frames
