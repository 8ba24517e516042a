// The map between a solid's stored coordinates and the model's own (plain data, Eigen only).
#pragma once
#include <Eigen/Core>
#include <cmath>

namespace mhx::geometry {

/// \brief Where a solid's coordinates sit in the model's own: model = centre + stored / scale.
/// The pipeline works on the solid moved and scaled to a canonical size (normalised()), so
/// that no tolerance of its own or of a library depends on the model's units or placement;
/// its outputs are mapped back with this.
struct Normalisation {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< the model point at the stored origin
  double scale = 1;                                  ///< stored lengths per model length

  Eigen::Vector3d to_model(const Eigen::Vector3d& p) const { return centre + p / scale; }
  Eigen::Vector3d from_model(const Eigen::Vector3d& p) const { return (p - centre) * scale; }
  /// A stored length, area or volume (`dimension` 1, 2, 3) in model units.
  double to_model(double value, int dimension) const { return value / std::pow(scale, dimension); }
  bool identity() const { return scale == 1 && centre == Eigen::Vector3d::Zero(); }
};

}  // namespace mhx::geometry
