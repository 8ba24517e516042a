// The line network: seeds at singularities, traces along the cross fields, continuation
// across medial edges, joins within r/3, smoothing.
#include "network/streamlines.h"

#include "network/tracer.h"

namespace mhx::network {

const char* to_string(LineEnd e) {
  switch (e) {
    case LineEnd::Open: return "open";
    case LineEnd::Boundary: return "boundary";
    case LineEnd::Singularity: return "singularity";
    case LineEnd::Streamline: return "streamline";
    case LineEnd::MedialEdge: return "medial_edge";
  }
  return "?";
}

double Streamline::length() const {
  double l = 0;
  for (size_t i = 1; i < polyline.size(); ++i) l += (polyline[i] - polyline[i - 1]).norm();
  return l;
}

LineNetwork trace_network(const medial::MedialObject& mo, const crossfield::CrossField& field,
                          const Singularities& sing, const geometry::BoundaryModel& model,
                          const geometry::ExactGeometry& exact, const NetworkParams& params,
                          const Closer& closer) {
  return detail::Tracer(mo, field, sing, model, exact, params, closer).run();
}

}  // namespace mhx::network
