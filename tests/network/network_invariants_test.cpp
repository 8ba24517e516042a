// Stage 5 invariants on every model of the binary's set: every streamline ends somewhere valid,
// every singularity has its streamlines, streamlines lie on their surface, boundary lines lie on
// the boundary, partition surfaces close; no singular point on a sheet border without a seam.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "network_support.h"

using namespace mhx;
using network::LineEnd;
using test::coincident_strips;
using test::expect_streamlines_by_valence;
using test::singular_point;

class NetworkOnEveryModel : public ::testing::TestWithParam<std::string> {};

// Every piece ends on the boundary, at a singularity, on another streamline, or on a medial
// edge where it is continued; none is left dangling.
TEST_P(NetworkOnEveryModel, EveryStreamlineEndsSomewhereValid) {
  const auto& c = test::network_case(GetParam());
  const auto& net = c.run.network;
  const auto& mo = c.run.medial;
  const auto& model = c.run.boundary;
  const auto& sing = c.run.singularities;
  EXPECT_EQ(net.dangling, 0);
  for (size_t i = 0; i < net.streamlines.size(); ++i) {
    const auto& s = net.streamlines[i];
    ASSERT_FALSE(s.polyline.empty()) << i;
    const Eigen::Vector3d end = s.polyline.back();
    switch (s.end) {
      case LineEnd::Open: ADD_FAILURE() << "piece " << i << " is dangling"; break;
      case LineEnd::Boundary:
        EXPECT_LT(c.exact->distance_to_boundary_fast(end), 0.5 * mo.spacing) << "piece " << i;
        break;
      case LineEnd::Singularity:
        ASSERT_GE(s.end_target, 0);
        EXPECT_LT((end - singular_point(sing.lines[s.end_target])).norm(), 1e-9) << "piece " << i;
        break;
      case LineEnd::Streamline: {
        ASSERT_GE(s.end_target, 0);
        double nearest = 1e300;
        for (const auto& x : net.streamlines[s.end_target].polyline) nearest = std::min(nearest, (x - end).norm());
        // Joined where the two came within r/3 (the end point is on the other line, up to smoothing).
        EXPECT_LT(nearest, 0.5 * mo.spacing) << "piece " << i << " (" << s.polyline.size() << " points, parent "
                                             << s.parent << ") joined " << s.end_target;
        break;
      }
      case LineEnd::MedialEdge:
        EXPECT_FALSE(s.children.empty()) << "piece " << i;
        for (const PieceId child_id : s.children) {
          const int ch = child_id.value;
          EXPECT_EQ(net.streamlines[ch].parent, PieceId(static_cast<int>(i)));
          EXPECT_LT((net.streamlines[ch].polyline.front() - end).norm(), 3 * mo.spacing) << "piece " << i;
          // A continuation keeps a boundary entity of its parent, or goes on from a concave
          // edge's strip to a face that the edge bounds, touched at the same point.
          const auto& child = net.streamlines[ch];
          std::vector<int> shared;
          for (const GeneratorId gid : child.associated) {
            const int g = gid.value;
            if (std::count(s.associated.begin(), s.associated.end(), gid)) {
              shared.push_back(g);
              continue;
            }
            const auto fc = network::closest_on_generator(mo.generators[g], model, *c.exact, end);
            for (const GeneratorId gp_id : s.associated) {
              const int gp = gp_id.value;
              const auto fp = network::closest_on_generator(mo.generators[gp], model, *c.exact, end);
              const bool one_concave = (mo.generators[g].kind == EntityKind::Face) != (mo.generators[gp].kind == EntityKind::Face);
              if (one_concave && fc && fp && (*fc - *fp).norm() < 0.05 * std::max(s.radius.back(), mo.spacing)) {
                shared.push_back(g);
                break;
              }
            }
          }
          EXPECT_FALSE(shared.empty()) << "piece " << i << " child " << ch;
        }
        break;
    }
  }
}

// 3 streamlines from a negative Type-2 point, 5 from a positive one (that many by construction:
// that they are the field's separatrices is checked on the paper's cases, fallback_seeds = 0);
// 3 or 5 at each end of a Type-1 line carried by a medial edge that is a medial vertex: one per
// touching generator, and one along the medial edge of each sheet that is a partition surface
// (the flip prism's; see PartitionSheets). This can fail: each needs a surface there holding
// its generator.
TEST_P(NetworkOnEveryModel, SingularitiesHaveTheirStreamlines) {
  expect_streamlines_by_valence(test::network_case(GetParam()), GetParam());
}

// Streamlines lie on their medial surface (those run along a medial edge, on its border, are
// the edge's own points: see PartitionSheets).
TEST_P(NetworkOnEveryModel, StreamlinesLieOnTheirSurface) {
  const auto& c = test::network_case(GetParam());
  const auto& mo = c.run.medial;
  const double diag = c.run.boundary.diagonal;
  std::map<int, network::SurfaceMesh> meshes;
  for (const auto& s : c.run.network.streamlines) {
    if (s.edge.valid()) continue;
    auto it = meshes.find(s.surface.value);
    if (it == meshes.end()) it = meshes.emplace(s.surface.value, network::build_surface_mesh(mo, s.surface)).first;
    for (size_t k = 1; k + 1 < s.polyline.size(); ++k) {  // the ends may sit on a seam or a singular point
      const auto p = network::closest_point(it->second, s.polyline[k]);
      EXPECT_LT((p.x - s.polyline[k]).norm(), 1e-3 * diag) << "surface " << s.surface.value;
    }
  }
}

// Boundary lines lie on the boundary, each point at one ball radius from its medial point (it
// is the end of a touching vector); partition surfaces have area and reach the boundary.
TEST_P(NetworkOnEveryModel, BoundaryLinesAndPartitionSurfaces) {
  const auto& c = test::network_case(GetParam());
  const auto& part = c.run.partition;
  const auto& net = c.run.network;
  const auto& mo = c.run.medial;
  EXPECT_LE(part.max_boundary_gap, 1e-3);
  EXPECT_EQ(part.missing_feet, 0);
  EXPECT_EQ(part.off_feet, 0);
  for (const auto& bl : part.boundary_lines) {
    if (!bl.streamline.valid()) continue;
    const auto& s = net.streamlines[bl.streamline.index()];
    ASSERT_EQ(bl.points.size(), s.polyline.size());
    ASSERT_EQ(bl.index.size(), bl.points.size());
    for (size_t k = 0; k < bl.points.size(); ++k) {
      EXPECT_EQ(bl.index[k], static_cast<int>(k));
      // The end on the boundary is extrapolated past the sheet's last ring of balls: there the
      // line and its boundary line meet up to a quarter of the spacing.
      if (k + 1 == bl.points.size() && s.end == LineEnd::Boundary) {
        EXPECT_LT((bl.points[k] - s.polyline[k]).norm(), 0.25 * mo.spacing) << "streamline " << bl.streamline;
        continue;
      }
      EXPECT_NEAR((bl.points[k] - s.polyline[k]).norm(), s.radius[k], 0.02 * s.radius[k] + 0.1 * mo.spacing)
          << "streamline " << bl.streamline << " point " << k;
    }
  }
  // The same strips as OpenCASCADE ruled faces: all valid, the same area as the meshes (up to
  // chords against smooth curves through the same points, and twisted quads split in two).
  for (const auto& pair : coincident_strips(part, 1e-4 * c.run.boundary.diagonal))
    ADD_FAILURE() << "two strips in one place: " << pair;
  const auto& faces = c.run.partition_faces;
  EXPECT_EQ(faces.invalid(), 0);
  double mesh_area = 0;
  std::vector<geometry::RuledStrip> strips;
  for (const auto& ps : part.surfaces) {
    mesh_area += ps.area;
    for (const auto& st : ps.strips) strips.push_back({st.line, st.feet, ps.id.value});
  }
  // Every strip gives faces, or every flat pair of strips made one (a plate's strips to its two
  // faces): one face each, or one planar triangle per segment of a fan onto one point.
  const double tol = app::Options{}.face_tolerance * c.run.boundary.diagonal;
  std::map<int, int> per_strip;
  for (size_t i = 0; i < faces.size(); ++i) ++per_strip[faces.strip(i)];
  EXPECT_EQ(per_strip.size(), geometry::merge_flat_pairs(strips, tol).size());
  EXPECT_LE(per_strip.size(), strips.size());
  EXPECT_NEAR(faces.area(), mesh_area, 0.03 * mesh_area + 1e-12);
  std::set<int> used;
  for (const auto& s : net.streamlines)
    if (s.partition.valid()) used.insert(s.partition.value);
  for (int p : used) {
    if (p >= static_cast<int>(part.surfaces.size())) continue;
    const auto& root_pieces = part.surfaces[p];
    // A root that joined another line at once (the separatrix between two singular points,
    // traced from the other end) has no surface of its own, nor have pieces on an earlier
    // one's medial line.
    std::set<PieceId> on_earlier_line;
    for (const auto& [piece, earlier] : part.same_line) on_earlier_line.insert(piece);
    bool only_stubs = true;
    for (size_t i = 0; i < net.streamlines.size(); ++i) {
      const auto& s = net.streamlines[i];
      if (s.partition.value == p && s.length() > mo.spacing && !on_earlier_line.count(PieceId(static_cast<int>(i)))) only_stubs = false;
    }
    if (only_stubs) continue;
    EXPECT_GT(root_pieces.area, 0) << "partition " << p;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, NetworkOnEveryModel, ::testing::ValuesIn(test::models_except({"s10o", "i10o"})),
                         [](const auto& info) { return test::model_name(info.param); });

class NetworkOnEveryModelAndCurved : public ::testing::TestWithParam<std::string> {};

// Nor is a singular point within that distance of a border of its sheet that is no medial edge
// (where the sheet goes on tangentially into another, away from the boundary): the separatrices
// of such a point reach that seam at once, and their partition surfaces cross each other.
TEST_P(NetworkOnEveryModelAndCurved, NoPointOnASheetBorderWithoutAMedialEdge) {
  const double within = network::SingularityParams{}.border_distance;
  {
    const std::string& in = GetParam();
    const auto& c = test::network_case(in);
    const auto& mo = c.run.medial;
    for (const auto& l : c.run.singularities.lines) {
      if (l.type != network::SingularityType::Type2) continue;
      const auto& s = mo.surfaces[l.surface.index()];
      std::map<std::pair<int, int>, int> uses;
      for (const auto& t : s.triangles)
        for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
      const Eigen::Vector3d x = singular_point(l);
      double d = 1e300;
      for (const auto& [e, n] : uses) {
        const auto& pa = mo.points[s.points[e.first]];
        const auto& pb = mo.points[s.points[e.second]];
        if (n != 1 || pa.radius <= mo.spacing || pb.radius <= mo.spacing) continue;
        const Eigen::Vector3d ab = pb.position - pa.position;
        const double t = std::clamp((x - pa.position).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
        d = std::min(d, (pa.position + t * ab - x).norm());
      }
      EXPECT_GE(d, within * mo.spacing) << in << ": singular point " << x.transpose();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, NetworkOnEveryModelAndCurved, ::testing::ValuesIn(test::models()),
                         [](const auto& info) { return test::model_name(info.param); });
