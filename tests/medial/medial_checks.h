// Shared by the medial tests.
#pragma once
#include <set>
#include <vector>

#include "medial/medial_object.h"

namespace mhx::test {

/// The boundary faces a medial edge or vertex touches (via its generators).
inline std::set<int> faces_of(const medial::MedialObject& mo, const std::vector<GeneratorId>& generators) {
  std::set<int> faces;
  for (const GeneratorId g : generators)
    if (mo.generators[g.index()].kind == EntityKind::Face) faces.insert(mo.generators[g.index()].members[0]);
  return faces;
}

}  // namespace mhx::test
