// Singularity lines on the paper's cases (stage 4): the prisms' Type-2 and Type-1 lines, none on
// the box, the half-disc's two, the flip prism's line entering where its frames flip.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "network/singularities.h"
#include "pipeline_cache.h"
#include "test_support.h"

using namespace mhx;
using test::fields_run;

namespace {

int count(const network::Singularities& s, network::SingularityType type, int index) {
  int n = 0;
  for (const auto& l : s.lines) n += l.type == type && l.index == index;
  return n;
}

}  // namespace

// Paper Fig. 9: a short triangular prism has one negative Type-2 line, a pentagonal one positive.
TEST(Singularities, ShortPrisms) {
  const auto& tri_run = fields_run("builtin:short_prism");
  const auto& tri = tri_run.singularities;
  EXPECT_EQ(tri.lines.size(), 1u);
  EXPECT_EQ(count(tri, network::SingularityType::Type2, +1), 1);
  const auto& pent_run = fields_run("builtin:short_prism:n=5");
  const auto& pent = pent_run.singularities;
  EXPECT_EQ(pent.lines.size(), 1u);
  EXPECT_EQ(count(pent, network::SingularityType::Type2, -1), 1);
  // The singular point is at the centre of the mid-surface.
  for (const auto* run : {&tri_run, &pent_run}) {
    const auto* s = &run->singularities;
    ASSERT_EQ(s->lines.size(), 1u);
    const Eigen::Vector3d mid = test::in_model(*run, s->lines[0].polyline[1]);
    EXPECT_LT(std::hypot(mid.x(), mid.y()), 0.1);
  }
}

// Paper Fig. 8: a long prism's central medial edge carries one Type-1 line: negative for a
// triangle, positive for a pentagon; it runs along the axis.
TEST(Singularities, LongPrisms) {
  for (const auto& [input, index] : {std::pair{"builtin:long_prism", +1}, std::pair{"builtin:long_prism:n=5", -1}}) {
    SCOPED_TRACE(input);
    const auto& run = fields_run(input);
    const auto& s = run.singularities;
    ASSERT_EQ(s.lines.size(), 1u);
    EXPECT_EQ(count(s, network::SingularityType::Type1, index), 1);
    const auto& l = s.lines[0];
    ASSERT_TRUE(l.edge.valid());
    for (const auto& p : l.polyline) EXPECT_LT(std::hypot(p.x(), p.y()), 1e-6);
    // The edge carrying it touches the side faces only (three or five of them).
    const auto& e = run.medial.edges[l.edge.index()];
    EXPECT_EQ(static_cast<int>(e.generators.size()), index > 0 ? 3 : 5);
  }
}

// A box needs no singularity; a thin half-disc plate needs two negative ones (paper Fig. 10).
TEST(Singularities, BoxAndHalfDisc) {
  EXPECT_TRUE(fields_run("builtin:box").singularities.lines.empty());
  const auto& hd = fields_run("builtin:half_disc").singularities;
  EXPECT_EQ(hd.lines.size(), 2u);
  EXPECT_EQ(count(hd, network::SingularityType::Type2, +1), 2);
}

// Paper Fig. 7: along the flip prism's central medial edge the angle between the touching
// vectors of the bottom and the twisted face passes 135° at mid-length (b = 45°). There the
// frames flip: the positive Type-1 line carried by the edge (two angles under 45°: 140°, 140°,
// 80° between the touching vectors) leaves it and enters the surface between those two faces.
TEST(Singularities, FlipPrismLineEntersWhereTheFramesFlip) {
  const auto& run = fields_run("builtin:flip_prism");
  const auto& mo = run.medial;
  const auto& b = run.boundary;
  std::vector<const network::SingularityLine*> entering, carried;
  for (const auto& l : run.singularities.lines) {
    if (l.type != network::SingularityType::Type1) continue;
    (l.surface.valid() ? entering : carried).push_back(&l);
  }
  ASSERT_EQ(entering.size(), 1u);
  const auto& in = *entering[0];
  EXPECT_TRUE(in.positive());
  EXPECT_NEAR(test::in_model(run, in.polyline.front()).z(), 3.0, 0.3);  // where b = 45°, halfway along
  EXPECT_GT(in.polyline.size(), 3u);               // traced into the surface
  // The surface lies between the bottom (the plane y = 0) and the twisted face.
  const auto& s = mo.surfaces[in.surface.index()];
  std::vector<geometry::SurfaceType> types;
  for (const GeneratorId g : s.generators) {
    ASSERT_EQ(mo.generators[g.index()].kind, EntityKind::Face);
    types.push_back(b.faces[mo.generators[g.index()].members[0]].type);
  }
  std::sort(types.begin(), types.end());
  EXPECT_EQ(types[0], geometry::SurfaceType::Plane);
  EXPECT_NE(types[1], geometry::SurfaceType::Plane);
  // The edge carries the positive line up to there, and nothing beyond.
  ASSERT_EQ(carried.size(), 1u);
  EXPECT_TRUE(carried[0]->positive());
  EXPECT_EQ(carried[0]->edge, in.edge);
  double zmax = 0;
  for (const auto& p : carried[0]->polyline) zmax = std::max(zmax, test::in_model(run, p).z());
  EXPECT_NEAR(zmax, 3.0, 0.3);
}
