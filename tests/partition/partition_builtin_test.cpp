// Partition surfaces on the built-in models: the open-border measure on hand-made strips, the flip
// prism's transition cut and its corner sheets as partition surfaces.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "network_support.h"

using namespace mhx;
using network::LineEnd;
using test::leaves;

// The open-border measure: a strip whose medial line is in the air is open along it; a second
// strip from the same line to the other side closes that line; their end segments are open
// unless they lie on the boundary (here the box's side faces).
TEST(PartitionOpenBorder, StripsEndingInsideTheSolidAreOpen) {
  const auto& c = test::network_case("builtin:box:lx=6,ly=4,lz=2");  // |x| ≤ 3, |y| ≤ 2, |z| ≤ 1
  using V = Eigen::Vector3d;
  const auto& n = c.run.solid.normalisation;  // the strips in the box's own units, stored normalised
  auto surface = [&](int id, double x0, double x1, double zfoot) {
    partition::PartitionSurface ps;
    ps.id = PartitionId(id);
    partition::Strip st;
    for (int i = 0; i <= 8; ++i) {
      const double x = x0 + (x1 - x0) * i / 8;
      st.line.push_back(n.from_model(V(x, 0, 0)));
      st.feet.push_back(n.from_model(V(x, 0, zfoot)));
    }
    ps.strips.push_back(st);
    return ps;
  };
  const double tol = 1e-6 * n.scale, cell = 0.5 * n.scale;
  const auto up = surface(0, -3, 3, 1), down = surface(1, -3, 3, -1);
  const auto alone = partition::open_border({up}, *c.exact, tol, cell);
  EXPECT_NEAR(test::in_model(c.run, alone.length), 6, 1e-9);  // its medial line, x from -3 to 3 at z = 0
  EXPECT_EQ(alone.worst_surface, PartitionId(0));
  EXPECT_NEAR(test::in_model(c.run, alone.worst), 1, 1e-9);  // the middle of the line is 1 from the top and bottom
  EXPECT_EQ(partition::open_border({up, down}, *c.exact, tol, cell).length, 0);
  const auto shorter = partition::open_border({surface(0, -1, 1, 1), surface(1, -1, 1, -1)}, *c.exact, tol, cell);
  EXPECT_NEAR(test::in_model(c.run, shorter.length), 4, 1e-9);  // the four end segments at x = ±1
}

// The flip prism: its positive Type-1 line runs up the axis, then enters the sheet of the
// corner whose angle opens past 45° and runs to that corner edge. The line's strips towards
// the two faces of that sheet go on along the entering line's; the one towards the third
// face is closed by streamlines from the transition across the two other sheets (and their
// closing strips): together a cut through the whole section there, where the blocks around
// the axis change their layout. Its flat triangles add up to the section's area at that
// height (the twisted face is ruled between the end edges B0C0 and B1C1, so the apex C moves
// linearly from C0 to C1 and the section with base AB = 2 has area C_y).
TEST(PartitionOpenBorder, FlipPrismTransitionCutsTheWholeSection) {
  const auto& flip_run = test::network_case("builtin:flip_prism");
  const auto& flip = flip_run.run.partition;
  EXPECT_EQ(flip.open.length, 0);
  const network::SingularityLine* carried = nullptr;
  for (const auto& l : flip_run.run.singularities.lines)
    if (l.type == network::SingularityType::Type1 && !l.surface.valid()) carried = &l;
  ASSERT_NE(carried, nullptr);
  const double z_t = test::in_model(flip_run.run, carried->polyline.back()).z();
  EXPECT_GT(z_t, 1);
  EXPECT_LT(z_t, 5);
  const double deg = std::acos(-1.0) / 180;
  const double c0y = 2 * std::sin(40 * deg) / std::sin(80 * deg) * std::sin(40 * deg);
  const double c1y = 2 * std::sin(50 * deg) * std::sin(40 * deg);
  const double section = c0y + z_t / 6 * (c1y - c0y);
  double flat = 0;
  for (const auto& ps : flip.surfaces)
    for (const auto& t : ps.triangles) {
      const Eigen::Vector3d n = (ps.points[t[1]] - ps.points[t[0]]).cross(ps.points[t[2]] - ps.points[t[0]]);
      if (n.norm() > 0 && std::abs(n.normalized().z()) > 0.95) flat += 0.5 * n.norm();
    }
  EXPECT_NEAR(test::in_model(flip_run.run, flat, 2), section, 0.05 * section);
  int from_transition = 0;
  for (const auto& sl : flip_run.run.network.streamlines)
    from_transition += !sl.parent.valid() && (sl.polyline.front() - carried->polyline.back()).norm() < 1e-9;
  EXPECT_EQ(from_transition, 2);  // one on each other sheet holding the third face
  EXPECT_GT(flip.closing_strips, 0);
}

// The flip prism's positive Type-1 line asks for 5 partition surfaces but lies on a seam of
// three generators. Besides its 3 strips towards the faces, the sheets of the two corners
// under 45° (A, and B until it opens past 45°: their touching vectors lie over 135° apart)
// are partition surfaces themselves, from the axis to those corner edges. At the line's end
// on the bottom medial vertex, each is bounded by a root run along its sheet's other medial
// edge to a corner of the end face (projected onto that face); where the line leaves the axis,
// by the streamline across sheet A and by the line entering sheet B. Halfway up, the five
// surfaces meet at the axis point: the section is cut in five there, as the index says.
TEST(PartitionSheets, FlipPrismCornerSheetsArePartitionSurfaces) {
  const auto& c = test::network_case("builtin:flip_prism");
  const auto& net = c.run.network;
  const auto& part = c.run.partition;
  const auto& sing = c.run.singularities;
  const auto& mo = c.run.medial;
  const double diag = c.run.boundary.diagonal;
  int carried = -1;
  for (size_t l = 0; l < sing.lines.size(); ++l)
    if (sing.lines[l].type == network::SingularityType::Type1 && !sing.lines[l].surface.valid()) carried = static_cast<int>(l);
  ASSERT_GE(carried, 0);
  const auto& axis = sing.lines[carried].polyline;
  ASSERT_GE(axis.size(), 3u);
  EXPECT_EQ(4 - sing.lines[carried].index, 5);
  const auto& sheets = net.sheet_partitions[carried];
  ASSERT_EQ(sheets.size(), 2u);
  EXPECT_EQ(part.sheet_surfaces, 2);
  auto distance = [](const partition::PartitionSurface& ps, const Eigen::Vector3d& x) {
    double d = 1e300;
    for (const auto& t : ps.triangles)
      d = std::min(d, (network::closest_on_triangle(x, ps.points[t[0]], ps.points[t[1]], ps.points[t[2]]) - x).norm());
    return d;
  };
  const Eigen::Vector3d mid = axis[axis.size() / 2];
  std::set<int> corners;
  for (const auto& sp : sheets) {
    const auto& ps = part.surfaces[sp.partition.index()];
    ASSERT_EQ(ps.strips.size(), 2u);  // the sheet, and its bottom root's strip onto the end face
    EXPECT_LT(distance(ps, mid), 1e-6 * diag);
    // It runs to corner edge A (x = y = 0) or B (x = 2, y = 0) at that height.
    const auto& n = c.run.solid.normalisation;
    const double z = n.to_model(mid).z();
    const double da = distance(ps, n.from_model({0, 0, z})), db = distance(ps, n.from_model({2, 0, z}));
    EXPECT_LT(std::min(da, db), 1e-4 * diag);
    corners.insert(da < db ? 0 : 1);
    // It lies on its medial sheet: every point of its rulings as far from the sheet's one face
    // as from the other (A's sheet is flat; B's twists a little).
    const auto gs = mo.surfaces[sp.surface.index()].generators;
    double off = -1;
    for (const auto& st : ps.strips) {
      if (std::find(st.line.begin(), st.line.end(), mid) == st.line.end()) continue;
      for (size_t i = 0; i < st.line.size(); ++i)  // each ruling's ends and middle
        for (double t : {0.0, 0.5, 1.0}) {
          const Eigen::Vector3d x = (1 - t) * st.line[i] + t * st.feet[i];
          const auto f0 = network::closest_on_generator(mo.generators[gs[0].index()], c.run.boundary, *c.exact, x);
          const auto f1 = network::closest_on_generator(mo.generators[gs[1].index()], c.run.boundary, *c.exact, x);
          ASSERT_TRUE(f0 && f1);
          off = std::max(off, std::abs((*f0 - x).norm() - (*f1 - x).norm()));
        }
    }
    EXPECT_GE(off, 0);
    EXPECT_LT(off, 1e-3 * diag) << "sheet " << sp.surface.value;
    // Bounded at the bottom vertex by a root along the sheet's medial edge to the end face's corner.
    ASSERT_TRUE(sp.piece[0].valid());
    const auto& root = net.streamlines[sp.piece[0].index()];
    EXPECT_FALSE(root.parent.valid());
    EXPECT_TRUE(root.edge.valid());
    EXPECT_EQ(root.end, LineEnd::Boundary);
    EXPECT_EQ(root.partition, sp.partition);
    EXPECT_LT((root.polyline.front() - axis.front()).norm(), 1e-9 * diag);
    const Eigen::Vector3d end = n.to_model(root.polyline.back());
    EXPECT_LT(std::min(end.norm(), (end - Eigen::Vector3d(2, 0, 0)).norm()), 1e-9 * n.to_model(diag, 1));
    const auto& edge = mo.edges[root.edge.index()];
    for (size_t k = 0; k < root.polyline.size(); ++k) {  // the medial edge's points: its balls touch the boundary
      EXPECT_NEAR(root.radius[k], c.exact->distance_to_boundary(root.polyline[k]), 1e-4 * diag) << k;
      if (k == 0 || k + 1 == root.polyline.size()) continue;  // the medial vertex, the solid's corner
      EXPECT_TRUE(std::any_of(edge.polyline.begin(), edge.polyline.end(),
                              [&](int p) { return mo.points[p].position == root.polyline[k]; })) << k;
    }
    EXPECT_NE(std::find(edge.surfaces.begin(), edge.surfaces.end(), sp.surface), edge.surfaces.end());
    // And at the top, where the line leaves the axis, by a streamline across it or the entering line.
    EXPECT_TRUE(sp.piece[1].valid() || sp.line[1].valid());
  }
  EXPECT_EQ(corners.size(), 2u);
  int at_axis = 0;
  for (const auto& ps : part.surfaces) at_axis += !ps.triangles.empty() && distance(ps, mid) < 1e-6 * diag;
  EXPECT_EQ(at_axis, 5);
  // No other model has such a line (each of their carried lines has as many touching
  // generators as its index asks for partition surfaces).
  for (const auto& in : {"builtin:long_prism", "builtin:long_prism:n=5", "builtin:short_prism:n=6",
                         "builtin:plate_holes"}) {
    size_t n = 0;
    for (const auto& sp : test::network_case(in).run.network.sheet_partitions) n += sp.size();
    EXPECT_EQ(n, 0u) << in;
  }
}
