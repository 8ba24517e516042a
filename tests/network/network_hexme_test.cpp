// The line network on HexMe models with curved faces: seams without medial edges crossed, closed
// pieces carried on across seams, ends at concave edges' ends, lines along seams, feet on faces,
// entering Type-1 lines, border points dropped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "network_support.h"

using namespace mhx;
using network::LineEnd;
using test::expect_streamlines_by_valence;
using test::leaves;
using test::singular_point;

// The curved generic HexMe models left out of NetworkOnEveryModel (a few of their boundary-line
// points are not one ball radius from their medial point) still have complete networks: no
// dangling end, every singularity with its streamlines, boundary lines on the boundary.
TEST(NetworkCurved, CompleteNetworks) {
  for (const std::string model : {"s10o_cyl_cutsphere.step", "i10o_simp.step"}) {
    const auto& c = test::network_case(test::model_path("hexme/" + model));
    EXPECT_EQ(c.run.network.dangling, 0) << model;
    expect_streamlines_by_valence(c, model);
    EXPECT_LE(c.run.partition.max_boundary_gap, 1e-3) << model;
  }
}

// A sheet may go on smoothly into another one where the nearest boundary entity changes: on
// i10o's plate (8 thick) the top face z = 0 ends at its concave edge under the rib, and the
// sheet between the plate's faces goes on into the one between the bottom and the rib's slope.
// The medial stage keeps no medial edge there: a piece reaching such a border goes on into the
// sheet continuing its own, where it reached it (its continuation starts within a mesh edge of
// the piece's end). Every piece that ends on the boundary ends at it.
TEST(NetworkSeams, SmoothSheetsMeetingWithoutAMedialEdgeAreCrossed) {
  for (const std::string model : {"i10o_simp.step", "s10o_cyl_cutsphere.step"}) {
    const auto& c = test::network_case(test::model_path("hexme/" + model));
    const auto& net = c.run.network;
    const auto& mo = c.run.medial;
    int across = 0;
    for (size_t i = 0; i < net.streamlines.size(); ++i) {
      const auto& sl = net.streamlines[i];
      if (sl.end == LineEnd::Boundary) {
        EXPECT_LT(c.exact->distance_to_boundary_fast(sl.polyline.back()), 0.5 * mo.spacing)
            << "piece " << i << " ends at " << sl.polyline.back().transpose();
      }
      if (sl.end != LineEnd::MedialEdge || sl.end_target >= 0) continue;
      // Continued where no medial edge is (end_target −1).
      const double edge = network::build_surface_mesh(mo, sl.surface).mean_edge;
      for (const PieceId ch : sl.children) {
        const auto& child = net.streamlines[ch.index()];
        EXPECT_NE(child.surface, sl.surface);
        if (child.polyline.size() < 2) continue;
        EXPECT_LT((child.polyline[1] - sl.polyline.back()).norm(), 2 * edge) << model << ": piece " << ch;
        ++across;
      }
    }
    // i10o: the lines along the plate from its four singular points, under the rib; s10o: the
    // separatrices reaching the sides of the wedge's quarter (NetworkSeams.TracesReaching…).
    EXPECT_GE(across, model == "i10o_simp.step" ? 4 : 2) << model;
  }
}

// A piece whose partition surface ends at its medial line is projected onto its sheet's other
// generator too. When the network knows it (the pipeline's closer), the piece also goes on
// across the seam it reaches into the sheets holding that generator, so the closing strip's
// end does not stop inside the solid. On i10o this more than halves the open border.
TEST(NetworkClosing, ClosedPiecesGoOnAcrossSeamsOntoTheGeneratorClosingThem) {
  const auto& c = test::network_case(test::model_path("hexme/i10o_simp.step"));
  const auto& net = c.run.network;
  const auto& mo = c.run.medial;
  const auto& b = c.run.boundary;
  ASSERT_FALSE(net.closed.empty());
  int carried = 0;
  for (const auto& [p, g] : net.closed) {
    const auto& sl = net.streamlines[p.index()];
    EXPECT_TRUE(std::binary_search(sl.associated.begin(), sl.associated.end(), g)) << "piece " << p;
    for (const PieceId child : sl.children) {
      const int ch = child.value;
      const auto& assoc = net.streamlines[ch].associated;
      carried += std::find(assoc.begin(), assoc.end(), g) != assoc.end();
    }
  }
  EXPECT_GT(carried, 0);
  EXPECT_GE(c.run.partition.closing_strips, static_cast<int>(net.closed.size()));
  // The same network traced without the closer: closing strips only, nothing carried on.
  const auto plain = network::trace_network(mo, c.run.crossfield, c.run.singularities, b, *c.exact);
  EXPECT_TRUE(plain.closed.empty());
  const auto part = partition::build_partition(mo, c.run.singularities, plain, b, *c.exact);
  EXPECT_GT(part.open.length, 2 * c.run.partition.open.length);
}

// A sheet between a face and a concave edge that ends on it runs into the edge's end, a vertex
// of the solid on both generators, where their feet do not meet along a convex edge. A piece
// ending on the boundary within two spacings of such a vertex ends at it (its strips then end
// on the boundary; a piece stopped short of the vertex leaves its end segment open). On these
// models no piece runs into such a vertex: the test checks that none ends near one.
TEST(NetworkEnds, PiecesRunningIntoAConcaveEdgesEndStopAtIt) {
  for (const char* model : {"s10o_cyl_cutsphere.step", "s14o_cube_corner_sub_sphere.step", "i10o_simp.step"}) {
    const auto& c = test::network_case(test::model_path(std::string("hexme/") + model));
    const auto& mo = c.run.medial;
    const auto& b = c.run.boundary;
    const double on = 1e-9 * b.diagonal;
    int at_corner = 0;
    for (const auto& sl : c.run.network.streamlines) {
      if (sl.end != LineEnd::Boundary || sl.edge.valid() || sl.polyline.size() < 2) continue;
      const auto gens = mo.surfaces[sl.surface.index()].generators;
      const Eigen::Vector3d x = sl.polyline.back();
      for (const auto& v : b.vertices) {
        const double d = (v.point - x).norm();
        if (d >= 2 * mo.spacing) continue;
        bool shared = true;
        for (const GeneratorId g : gens) {
          const auto f = network::closest_on_generator(mo.generators[g.index()], b, *c.exact, v.point);
          shared = shared && f && (*f - v.point).norm() <= on;
        }
        if (!shared) continue;
        if (d < on) {
          ++at_corner;
          continue;
        }
        // Where the two feet meet along a convex edge the piece ends there instead.
        const auto f0 = network::closest_on_generator(mo.generators[gens[0].index()], b, *c.exact, x);
        const auto f1 = network::closest_on_generator(mo.generators[gens[1].index()], b, *c.exact, x);
        EXPECT_TRUE(f0 && f1 && (*f0 - *f1).norm() < 0.5 * mo.spacing)
            << model << ": piece ends " << d << " from a vertex on both its generators";
      }
    }
    std::cout << model << ": " << at_corner << " pieces end at a vertex on both their generators\n";
  }
}

// A piece running along a seam has, as points of its line, the points where other pieces
// crossed that seam (their ends there): their partition surfaces then meet along the segments
// from that point to its feet, which both have; otherwise their strips cross each other's
// triangles there (a crossing pair). Of these models, the cube with a spherical corner (s14o)
// has lines along a seam that others cross.
TEST(NetworkSeams, LinesAlongASeamHaveItsCrossingPoints) {
  int shared = 0;
  for (const char* model : {"s10o_cyl_cutsphere.step", "s14o_cube_corner_sub_sphere.step", "i10o_simp.step"}) {
    const auto& c = test::network_case(test::model_path(std::string("hexme/") + model));
    const auto& net = c.run.network;
    const auto& mo = c.run.medial;
    for (const auto& along : net.streamlines) {
      if (!along.along_seam || !along.parent.valid() || along.polyline.size() < 2) continue;
      const int seam = net.streamlines[along.parent.index()].end_target;
      const double edge = network::build_surface_mesh(mo, along.surface).mean_edge;
      for (const auto& o : net.streamlines) {
        if (o.end != LineEnd::MedialEdge || o.end_target != seam || o.children.empty() || &o == &along) continue;
        const Eigen::Vector3d x = o.polyline.back();
        if ((x - along.polyline.front()).norm() < edge || (x - along.polyline.back()).norm() < edge) continue;
        double d = 1e300;
        for (size_t k = 0; k + 1 < along.polyline.size(); ++k) {
          const Eigen::Vector3d e = along.polyline[k + 1] - along.polyline[k];
          const double t = std::clamp((x - along.polyline[k]).dot(e) / std::max(e.squaredNorm(), 1e-300), 0.0, 1.0);
          d = std::min(d, (along.polyline[k] + t * e - x).norm());
        }
        if (d > edge) continue;
        const bool has = std::count(along.polyline.begin(), along.polyline.end(), x) > 0;
        EXPECT_TRUE(has) << model << ": a crossing " << d << " from a line along its seam";
        shared += has;
      }
    }
  }
  EXPECT_GT(shared, 0);
}

// s10o's wedge leaves a quarter of the cylinder under the face z = 5 (x, y > 0): its mid-sheet
// z = 2.5 has one negative Type-2 point, whose three separatrices run to the arc and to the
// sides x = 0 and y = 0. Those sides are no medial edge: there the sheet goes on tangentially
// into the sheets between the bottom and the wedge's concave edges. A trace reaching such a
// side goes on where it reaches it, into the sheet continuing its own, not from the nearest
// medial edge within half a ball radius (the arc, 0.9 away), which would turn the line along
// the side and make its partition surface cross the plane y = 0's.
TEST(NetworkSeams, TracesReachingATangentSeamCrossItThere) {
  const auto& c = test::network_case(test::model_path("hexme/s10o_cyl_cutsphere.step"));
  const auto& net = c.run.network;
  const auto& mo = c.run.medial;
  const auto& lines = c.run.singularities.lines;
  int line = -1;
  for (size_t l = 0; l < lines.size(); ++l) {
    const Eigen::Vector3d x = test::in_model(c.run, singular_point(lines[l]));
    if (lines[l].type == network::SingularityType::Type2 && std::abs(x.z() - 2.5) < 0.1 && x.x() > 0.5 && x.y() > 0.5)
      line = static_cast<int>(l);
  }
  ASSERT_GE(line, 0);
  int on_arc = 0, on_side = 0;
  for (const auto& s : net.streamlines) {
    if (s.parent.valid() || s.singularity.value != line) continue;
    const Eigen::Vector3d x = test::in_model(c.run, s.polyline.back());
    const double spacing = test::in_model(c.run, mo.spacing);
    if (std::abs(std::hypot(x.x(), x.y()) - 2.5) < spacing) {
      ++on_arc;
    } else if (std::min(std::abs(x.x()), std::abs(x.y())) < 0.5 * spacing) {
      ++on_side;
      EXPECT_EQ(s.end, LineEnd::MedialEdge) << x.transpose();
      EXPECT_FALSE(s.children.empty()) << x.transpose();
    } else {
      ADD_FAILURE() << "a separatrix ends at " << x.transpose();
    }
  }
  EXPECT_EQ(on_arc, 1);
  EXPECT_EQ(on_side, 2);
}

// The foot of a point on a face generator is the face's nearest point. Where the nearest point
// of the face's surface lies just outside its trimmed domain (on its border), the projection
// finds another extremum inside it: from s10o's sheets near z = 5, the sphere's far side,
// 7.8 away instead of 2.2. Such a point's foot is on the face's border, so no point of its
// edges may be nearer than the foot.
TEST(NetworkLookup, FootOnAFaceIsItsNearestPoint) {
  const auto& c = test::network_case(test::model_path("hexme/s10o_cyl_cutsphere.step"));
  const auto& mo = c.run.medial;
  const auto& b = c.run.boundary;
  int on_border = 0;
  for (size_t i = 0; i < mo.points.size(); i += 7) {
    const Eigen::Vector3d& x = mo.points[i].position;
    for (const auto& g : mo.generators) {
      if (g.kind != EntityKind::Face) continue;
      const auto foot = network::closest_on_generator(g, b, *c.exact, x);
      ASSERT_TRUE(foot.has_value());
      const double d = (*foot - x).norm();
      double nearest_edge = 1e300;
      for (int f : g.members)
        for (EdgeId e : b.faces[f].edges)
          if (const auto q = c.exact->project_to_edge(e, x)) nearest_edge = std::min(nearest_edge, q->distance);
      EXPECT_LE(d, nearest_edge + 1e-9 * b.diagonal) << "at " << x.transpose();
      on_border += d >= nearest_edge - 1e-9 * b.diagonal;
    }
  }
  EXPECT_GT(on_border, 0);
}

// A continuation that sets off along the seam it crosses (within 25°) carries the partition
// surface along the seam, projected onto the generators the ball touches at its start (the
// seam point), not onto its sheet's other generator unless touched there: a piece along a seam
// that took the sheet's other generator too would give a strip whose ends nothing covers.
// These models' partition surfaces close, with no crossing.
TEST(NetworkSeams, PiecesAlongASeamFollowItTogether) {
  int along = 0;
  for (const char* model : {"i10o_simp.step", "s14o_cube_corner_sub_sphere.step", "s10o_cyl_cutsphere.step"}) {
    const auto& c = test::network_case(test::model_path(std::string("hexme/") + model));
    const auto& net = c.run.network;
    const auto& mo = c.run.medial;
    EXPECT_EQ(c.run.partition.open.length, 0) << model;
    EXPECT_EQ(c.run.partition.crossings.size(), 0u) << model;
    for (const auto& s : net.streamlines) {
      if (!s.along_seam) continue;
      ++along;
      const auto& start = s.polyline.front();
      for (const GeneratorId gid : s.associated) {
        const int g = gid.value;
        const auto foot = network::closest_on_generator(mo.generators[g], c.run.boundary, *c.exact, start);
        ASSERT_TRUE(foot.has_value());
        EXPECT_NEAR((*foot - start).norm(), s.radius.front(), 0.05 * s.radius.front() + mo.spacing) << model;
      }
    }
  }
  EXPECT_GT(along, 0);
  // Not one sampling's luck (seeds 2–4 close too; seed 2 tested).
  app::Options opt;
  opt.check_stride = 50;
  opt.medial.seed = 2;
  const auto other = app::run_network(test::model_path("hexme/i10o_simp.step"), opt, {});
  EXPECT_EQ(other.network.dangling, 0);
  EXPECT_EQ(other.partition.open.length, 0);
  EXPECT_TRUE(other.partition.crossings.empty());
}

// Type-1 lines entering a surface (i10o: where the two carried lines along the rib's foot
// leave their medial edges). The two that enter the plate's mid-surface from either side run
// to each other: they are one line across it, not two on top of each other. Streamlines meet
// them as they meet each other (so no partition surface crosses theirs), and the two that
// reach a seam of the rib carry on across it (so their strips do not stop inside the solid).
TEST(NetworkEnteringLines, OneLineAcrossTheSheetMetByStreamlinesAndCarriedOnAcrossSeams) {
  const auto& c = test::network_case(test::model_path("hexme/i10o_simp.step"));
  const auto& sing = c.run.singularities;
  const auto& net = c.run.network;
  const auto& part = c.run.partition;
  std::vector<Eigen::Vector3d> carried_ends;
  for (const auto& l : sing.lines)
    if (l.type == network::SingularityType::Type1 && !l.surface.valid())
      carried_ends.insert(carried_ends.end(), {l.polyline.front(), l.polyline.back()});
  auto at_carried_end = [&](const Eigen::Vector3d& x) {
    return std::any_of(carried_ends.begin(), carried_ends.end(), [&](const auto& e) { return (e - x).norm() < 1e-9; });
  };
  int entering = 0, across = 0;
  std::set<PartitionId> entering_partitions;
  for (size_t l = 0; l < sing.lines.size(); ++l) {
    const auto& line = sing.lines[l];
    if (line.type != network::SingularityType::Type1 || !line.surface.valid()) continue;
    ++entering;
    across += at_carried_end(line.polyline.front()) && at_carried_end(line.polyline.back());
    for (const auto& [g, pid] : net.line_partitions[l]) entering_partitions.insert(pid);
  }
  EXPECT_EQ(entering, 3);
  EXPECT_EQ(across, 1);
  ASSERT_EQ(entering_partitions.size(), 6u);
  for (const auto& [a, b] : part.crossings)
    EXPECT_FALSE(entering_partitions.count(a) || entering_partitions.count(b)) << a << " crosses " << b;
  for (const auto& sg : part.open.segments)
    EXPECT_FALSE(entering_partitions.count(sg.surface)) << "partition " << sg.surface << " open at " << sg.a.transpose();
  // Some streamlines end on an entering line (the plate's two positive points' separatrices).
  int on_entering = 0;
  for (const auto& sl : net.streamlines)
    on_entering += sl.end == LineEnd::Singularity && sing.lines[sl.end_target].type == network::SingularityType::Type1;
  EXPECT_GT(on_entering, 0);
}

// s05o, a cube with a dome on its face y = 1, is symmetric under quarter turns about the
// dome's axis. Its cross fields have positive points within half a spacing of the medial edges
// running from the centre to the top corners (not at every corner): points of the sheet's first
// ring of triangles, where the field is that of the border's frames. Their streamlines would
// run into the edge at once and their partition surfaces cross. They are dropped as border
// points: what is left is symmetric, and no partition surface crosses another.
TEST(NetworkSingularities, PointsOnASheetBorderAreDropped) {
  const auto& c = test::network_case(test::model_path("hexme/s05o_cube_sphere.step"));
  const auto& sing = c.run.singularities;
  const auto& mo = c.run.medial;
  EXPECT_GT(sing.border_points, 0);
  std::vector<Eigen::Vector3d> points;
  for (const auto& l : sing.lines)
    if (l.type == network::SingularityType::Type2) points.push_back(singular_point(l));
  for (const auto& p : points) {
    const Eigen::Vector3d turned(-p.z(), p.y(), p.x());  // a quarter turn about the y axis
    const bool has_image = std::any_of(points.begin(), points.end(), [&](const auto& q) { return (q - turned).norm() < 2 * mo.spacing; });
    EXPECT_TRUE(has_image) << "no singular point a quarter turn from " << p.transpose();
  }
  EXPECT_TRUE(c.run.partition.crossings.empty()) << c.run.partition.crossings.size() << " pairs";
  EXPECT_EQ(c.run.partition.open.length, 0);
}

// The cylinder with a cut sphere (HexMe s10o) has singular points next to such a border: they
// are dropped, and its partition surfaces do not cross.
TEST(NetworkSingularities, PointsNextToATangentSeamAreDropped) {
  const auto& s10o = test::network_case(test::model_path("hexme/s10o_cyl_cutsphere.step")).run;
  EXPECT_GT(s10o.singularities.border_points, 0);
  EXPECT_TRUE(s10o.partition.crossings.empty());
}
