// Partition surfaces on the HexMe models with curved faces: closed without crossings, and one foot
// where a face and its edge nearly agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "network_support.h"

using namespace mhx;
using network::LineEnd;
using test::coincident_strips;

// The generic HexMe models with curved faces close too: their partition surfaces end on the
// boundary or on each other, and meet only along shared lines (docs/method.md, stage 6, lists
// the rules this takes: entering lines met and carried on, closing rounds, seams without medial
// edges crossed, pieces along seams, feet moved at seam points, border points dropped).
TEST(PartitionOpenBorder, CurvedHexMeModelsCloseWithoutCrossings) {
  for (const std::string model : {"s10o_cyl_cutsphere.step", "s14o_cube_corner_sub_sphere.step", "i10o_simp.step"}) {
    const auto& run = test::network_case(test::model_path("hexme/" + model)).run;
    const auto& p = run.partition;
    EXPECT_EQ(p.open.length, 0) << model << ": surface " << p.open.worst_surface << " ends " << p.open.worst
                                << " inside at " << p.open.worst_at.transpose();
    EXPECT_TRUE(p.crossings.empty()) << model << ": " << p.crossings.size() << " crossing pairs";
    // Two pieces tracing one medial line towards each other give it one strip per generator,
    // not two in one place (which would also hide open border: each covers the other's end
    // segments).
    for (const auto& pair : coincident_strips(p, 1e-4 * run.boundary.diagonal))
      ADD_FAILURE() << model << ": two strips in one place: " << pair;
  }
}

// At a seam a piece and its continuation may run to a face and to a concave edge bounding it,
// whose feet from the seam point nearly agree (the medial edge's sample lies a little off the
// true seam). The face's foot then moves onto the edge's, so that the two strips' end segments
// there are one and leave no wedge open: on s10o and i10o no such pair of feet stays apart.
TEST(PartitionSeams, NearlyAgreeingFeetOfAFaceAndItsEdgeAreOne) {
  for (const char* model : {"s10o_cyl_cutsphere.step", "i10o_simp.step"}) {
    const auto& c = test::network_case(test::model_path(std::string("hexme/") + model));
    const auto& net = c.run.network;
    const auto& mo = c.run.medial;
    const auto& b = c.run.boundary;
    // Per piece: its boundary lines' first and last feet, by generator (its own generators:
    // closing strips, decided later, are not matched at seams).
    std::map<std::pair<PieceId, GeneratorId>, std::pair<Eigen::Vector3d, Eigen::Vector3d>> ends;
    for (const auto& bl : c.run.partition.boundary_lines) {
      if (!bl.streamline.valid() || bl.points.empty()) continue;
      const auto& sl = net.streamlines[bl.streamline.index()];
      if (bl.index.front() == 0 && bl.index.back() + 1 == static_cast<int>(sl.polyline.size()) &&
          std::count(sl.associated.begin(), sl.associated.end(), bl.generator))
        ends[{bl.streamline, bl.generator}] = {bl.points.front(), bl.points.back()};
    }
    // Per (piece, generator) at a seam: the continuations' first feet on generators only they
    // run to, within a quarter radius and lying on the piece's generator too. The piece's
    // foot must be one of them (with several continuations it can only go to one).
    int merged = 0, apart = 0, wedges = 0;
    const double same = 1e-6 * b.diagonal;
    for (const auto& [key, fp] : ends) {
      const auto& sl = net.streamlines[key.first.index()];
      if (sl.end != LineEnd::MedialEdge) continue;
      std::vector<Eigen::Vector3d> near;
      for (const PieceId child : sl.children)
        for (const auto& [key2, fc] : ends) {
          if (key2.first != child) continue;
          const auto& assoc = net.streamlines[child.index()].associated;
          if (std::count(assoc.begin(), assoc.end(), key.second) ||
              std::count(sl.associated.begin(), sl.associated.end(), key2.second))
            continue;
          if ((fp.second - fc.first).norm() >= 0.25 * sl.radius.back()) continue;
          const auto back = network::closest_on_generator(mo.generators[key.second.index()], b, *c.exact, fc.first);
          if (back && (*back - fc.first).norm() <= same) near.push_back(fc.first);
        }
      // And every continuation's foot near it that could lie there (the piece's foot is on
      // the closure of its generator) does: with several continuations, each goes to the
      // one foot (at a corner where a wedge's axis edge ends, a foot on the face along that
      // edge left up it would leave a wedge open).
      for (const PieceId child : sl.children)
        for (const auto& [key2, fc] : ends) {
          if (key2.first != child || std::count(sl.associated.begin(), sl.associated.end(), key2.second)) continue;
          if ((fp.second - fc.first).norm() >= 0.25 * sl.radius.back()) continue;
          const auto there = network::closest_on_generator(mo.generators[key2.second.index()], b, *c.exact, fp.second);
          if (there && (*there - fp.second).norm() <= same) wedges += (fc.first - fp.second).norm() > same;
        }
      if (near.empty()) continue;
      const bool one = std::any_of(near.begin(), near.end(), [&](const auto& f) { return (f - fp.second).norm() <= same; });
      merged += one;
      apart += !one;
    }
    EXPECT_GT(merged, 0) << model;
    EXPECT_EQ(apart, 0) << model;
    EXPECT_EQ(wedges, 0) << model;
  }
}
