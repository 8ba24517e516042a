// Shared by the medial tests.
#pragma once
#include <set>
#include <vector>

#include "medial/medial_object.h"

namespace mhx::test {

/// The boundary faces a medial edge or vertex touches (via its generators).
inline std::set<int> faces_of(const medial::MedialObject& mo, const std::vector<int>& generators) {
  std::set<int> faces;
  for (int g : generators)
    if (mo.generators[g].kind == EntityKind::Face) faces.insert(mo.generators[g].members[0]);
  return faces;
}

}  // namespace mhx::test
