#include "medial/validate.h"

#include <algorithm>
#include <cmath>

namespace mhx::medial {

MedialCheck check_medial(const MedialObject& mo, const geometry::ExactGeometry& exact, double diagonal, int stride,
                         bool check_entities, bool brep_extrema) {
  MedialCheck out;
  stride = std::max(1, stride);
  for (size_t i = 0; i < mo.points.size(); i += stride) {
    const MedialPoint& p = mo.points[i];
    const double d = brep_extrema ? exact.distance_to_boundary(p.position) : exact.distance_to_boundary_fast(p.position);
    const double err = std::abs(d - p.radius) / diagonal;
    if (err > out.max_radius_error) out.max_radius_error = err, out.worst_point = static_cast<int>(i);
    for (const Touch& t : p.touches) {
      out.max_touch_length_error = std::max(out.max_touch_length_error, std::abs(t.vector.norm() - p.radius) / diagonal);
      if (check_entities)
        out.max_touch_entity_error =
            std::max(out.max_touch_entity_error, exact.distance_to_entity(t.entity, p.position + t.vector) / diagonal);
    }
    ++out.checked;
  }
  return out;
}

}  // namespace mhx::medial
