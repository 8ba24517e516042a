// Stages 5–6: the line network (streamlines from every singularity, continued across medial
// edges, ending somewhere valid), boundary lines on the boundary, partition surfaces; and the
// paper's own cases.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "network/lookup.h"
#include "network/surface_mesh.h"
#include "partition/partition.h"
#include "test_support.h"

using namespace mhx;
using network::LineEnd;

namespace {

struct Cached {
  app::NetworkRun run;
  std::unique_ptr<geometry::ExactGeometry> exact;
};

const Cached& network_run(const std::string& input) {
  static std::map<std::string, std::unique_ptr<Cached>> cache;
  auto it = cache.find(input);
  if (it == cache.end()) {
    app::NetworkOptions opt;
    opt.fields.medial.check_stride = 50;
    auto c = std::make_unique<Cached>();
    c->run = app::run_network(input, opt, {});
    c->exact = std::make_unique<geometry::ExactGeometry>(c->run.fields.medial.solid, c->run.fields.medial.boundary);
    it = cache.emplace(input, std::move(c)).first;
  }
  return *it->second;
}

/// Inputs whose network is complete: every built-in model and the HexMe models listed.
std::vector<std::string> network_inputs() {
  std::vector<std::string> in = test::builtin_specs();
  for (const char* m : {"s01o_cube.step", "s02o_prism.step", "s03o_pentagon.step", "s04o_tetrahedron.step",
                        "s05o_cube_sphere.step", "s06o_dodecahedron.step", "s07o_notch.step", "s09o_bridge.step",
                        "s14o_cube_corner_sub_sphere.step"})
    in.push_back(test::model_path(std::string("hexme/") + m));
  return in;
}

/// The leaves of a root's tree of pieces (pieces without children).
std::vector<int> leaves(const network::LineNetwork& net, int root) {
  std::vector<int> out, stack{root};
  while (!stack.empty()) {
    const int p = stack.back();
    stack.pop_back();
    if (net.streamlines[p].children.empty()) out.push_back(p);
    for (int c : net.streamlines[p].children) stack.push_back(c);
  }
  return out;
}

/// The point where a singularity line crosses its surface (Type-2) or its first point.
Eigen::Vector3d singular_point(const network::SingularityLine& l) {
  return l.type == network::SingularityType::Type2 && l.polyline.size() == 3 ? l.polyline[1] : l.polyline.front();
}

/// Pairs of strips lying in one place: most of one's medial points and feet within `tol` of
/// the other's (two pieces tracing one medial line, both projected onto one generator). The
/// splitter would get two faces there, and the regions between them slivers. Each pair as
/// "partition a / partition b at x".
std::vector<std::string> coincident_strips(const partition::Partition& part, double tol) {
  std::vector<std::pair<int, const partition::Strip*>> strips;
  for (const auto& ps : part.surfaces)
    for (const auto& st : ps.strips)
      if (st.line.size() >= 4) strips.emplace_back(ps.id, &st);
  auto near_all = [&](const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
    size_t hits = 0;
    for (const auto& x : a)
      hits += std::any_of(b.begin(), b.end(), [&](const auto& y) { return (x - y).norm() < tol; });
    return hits >= 0.8 * a.size();
  };
  std::vector<std::string> out;
  for (size_t i = 0; i < strips.size(); ++i)
    for (size_t j = i + 1; j < strips.size(); ++j) {
      const auto& a = *strips[i].second;
      const auto& b = *strips[j].second;
      if (!near_all(a.line, b.line) || !near_all(a.feet, b.feet)) continue;
      std::ostringstream os;
      os << "partition " << strips[i].first << " / " << strips[j].first << " at " << a.line.front().transpose();
      out.push_back(os.str());
    }
  return out;
}

/// Each Type-2 point has as many streamlines as its valence (3 or 5 by its sign); each carried
/// Type-1 line that many at each end seeded on a medial vertex.
void expect_streamlines_by_valence(const Cached& c, const std::string& model) {
  const auto& net = c.run.network;
  const auto& sing = c.run.fields.singularities;
  ASSERT_EQ(net.roots.size(), sing.lines.size()) << model;
  for (size_t l = 0; l < sing.lines.size(); ++l) {
    const auto& line = sing.lines[l];
    const int valence = 4 - line.index;
    if (line.type == network::SingularityType::Type2) {
      EXPECT_EQ(static_cast<int>(net.roots[l].size()), valence) << model << ": line " << l;
    } else if (!line.surface.valid() && line.edge.valid()) {
      // Ends at a medial vertex are seeded (an end inside a medial edge, where the line
      // enters a surface, or on the boundary is not).
      EXPECT_EQ(static_cast<int>(net.roots[l].size()), net.seeded_ends[l] * valence) << model << ": line " << l;
    }
  }
}

}  // namespace

class NetworkOnEveryModel : public ::testing::TestWithParam<std::string> {};

// Every piece ends on the boundary, at a singularity, on another streamline, or on a medial
// edge where it is continued; none is left dangling.
TEST_P(NetworkOnEveryModel, EveryStreamlineEndsSomewhereValid) {
  const auto& c = network_run(GetParam());
  const auto& net = c.run.network;
  const auto& mo = c.run.fields.medial.medial;
  const auto& model = c.run.fields.medial.boundary;
  const auto& sing = c.run.fields.singularities;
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
        for (int ch : s.children) {
          EXPECT_EQ(net.streamlines[ch].parent, static_cast<int>(i));
          EXPECT_LT((net.streamlines[ch].polyline.front() - end).norm(), 3 * mo.spacing) << "piece " << i;
          // A continuation keeps a boundary entity of its parent, or goes on from a concave
          // edge's strip to a face that the edge bounds, touched at the same point.
          const auto& child = net.streamlines[ch];
          std::vector<int> shared;
          for (int g : child.associated) {
            if (std::count(s.associated.begin(), s.associated.end(), g)) {
              shared.push_back(g);
              continue;
            }
            const auto fc = network::closest_on_generator(mo.generators[g], model, *c.exact, end);
            for (int gp : s.associated) {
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
  expect_streamlines_by_valence(network_run(GetParam()), GetParam());
}

// Streamlines lie on their medial surface (those run along a medial edge, on its border, are
// the edge's own points: see PartitionSheets).
TEST_P(NetworkOnEveryModel, StreamlinesLieOnTheirSurface) {
  const auto& c = network_run(GetParam());
  const auto& mo = c.run.fields.medial.medial;
  const double diag = c.run.fields.medial.boundary.diagonal;
  std::map<int, network::SurfaceMesh> meshes;
  for (const auto& s : c.run.network.streamlines) {
    if (s.edge >= 0) continue;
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
  const auto& c = network_run(GetParam());
  const auto& part = c.run.partition;
  const auto& net = c.run.network;
  const auto& mo = c.run.fields.medial.medial;
  EXPECT_LE(part.max_boundary_gap, 1e-3);
  EXPECT_EQ(part.missing_feet, 0);
  EXPECT_EQ(part.off_feet, 0);
  for (const auto& bl : part.boundary_lines) {
    if (bl.streamline < 0) continue;
    const auto& s = net.streamlines[bl.streamline];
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
  for (const auto& pair : coincident_strips(part, 1e-4 * c.run.fields.medial.boundary.diagonal))
    ADD_FAILURE() << "two strips in one place: " << pair;
  const auto& faces = c.run.partition_faces;
  EXPECT_EQ(faces.invalid(), 0);
  double mesh_area = 0;
  std::vector<geometry::RuledStrip> strips;
  for (const auto& ps : part.surfaces) {
    mesh_area += ps.area;
    for (const auto& st : ps.strips) strips.push_back({st.line, st.feet, ps.id});
  }
  // Every strip gives faces, or every flat pair of strips made one (a plate's strips to its two
  // faces): one face each, or one planar triangle per segment of a fan onto one point.
  const double tol = app::NetworkOptions{}.face_tolerance * c.run.fields.medial.boundary.diagonal;
  std::map<int, int> per_strip;
  for (size_t i = 0; i < faces.size(); ++i) ++per_strip[faces.strip(i)];
  EXPECT_EQ(per_strip.size(), geometry::merge_flat_pairs(strips, tol).size());
  EXPECT_LE(per_strip.size(), strips.size());
  EXPECT_NEAR(faces.area(), mesh_area, 0.03 * mesh_area + 1e-12);
  std::set<int> used;
  for (const auto& s : net.streamlines)
    if (s.partition >= 0) used.insert(s.partition);
  for (int p : used) {
    if (p >= static_cast<int>(part.surfaces.size())) continue;
    const auto& root_pieces = part.surfaces[p];
    // A root that joined another line at once (the separatrix between two singular points,
    // traced from the other end) has no surface of its own, nor have pieces on an earlier
    // one's medial line.
    std::set<int> on_earlier_line;
    for (const auto& [piece, earlier] : part.same_line) on_earlier_line.insert(piece);
    bool only_stubs = true;
    for (size_t i = 0; i < net.streamlines.size(); ++i) {
      const auto& s = net.streamlines[i];
      if (s.partition == p && s.length() > mo.spacing && !on_earlier_line.count(static_cast<int>(i))) only_stubs = false;
    }
    if (only_stubs) continue;
    EXPECT_GT(root_pieces.area, 0) << "partition " << p;
  }
}

INSTANTIATE_TEST_SUITE_P(Network, NetworkOnEveryModel, ::testing::ValuesIn(network_inputs()),
                         [](const auto& info) {
                           std::string n = info.param.substr(info.param.find_last_of("/:") + 1);
                           if (info.param.rfind("builtin:", 0) == 0) n = info.param.substr(8);
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// The generic HexMe models not in the list above. Their networks are complete (no dangling
// end since the medial stage's sheets lost their holes on i10o; every singularity has its
// streamlines) and their boundary lines lie on
// the boundary, but a few boundary-line points are not one ball radius from their medial point
// (s10o: pieces continued next to the cylinder's near-degenerate axis; i10o: two pieces ending
// on the boundary 25 units from their boundary line's end), so the parametrised tests above
// would fail on them. This keeps those counts from growing while they are worked on (they
// were 13 and 2 with the harmonic cross fields, 15 and 4 since the diffusion steps; s10o 16
// since pieces go on past its concave edge's feet into the sheets of the faces it bounds; 14
// and 6 since a continuation takes the side of the seam where its sheet's mesh lies: on i10o
// two continuations now run elsewhere and end near a convex edge, their last point one radius
// from it; s10o 15 since closed pieces go on across seams onto the generator that closed them,
// which took its open border from 2.09 to 1.60 diagonals; i10o 4 since the pieces along the
// seam over its hole lie on it: traced on its sheet, 35 of their feet on the slope face
// across the seam were off; s10o 11 since its medial object has no sheets between a generator
// and one in its closure; s10o 9 and i10o 3 since pieces running into a concave edge's end
// stop there; s10o 7 and i10o 1 since traces reaching a seam go on there rather than from a
// medial edge farther away).
TEST(NetworkKnownGaps, CompleteNetworksWithAFewBoundaryLinesOff) {
  const std::map<std::string, int> most_off = {{"s10o_cyl_cutsphere.step", 7}, {"i10o_simp.step", 1}};
  for (const auto& [model, most] : most_off) {
    const auto& c = network_run(test::model_path("hexme/" + model));
    const auto& net = c.run.network;
    const auto& mo = c.run.fields.medial.medial;
    EXPECT_EQ(net.dangling, 0) << model;
    expect_streamlines_by_valence(c, model);
    EXPECT_LE(c.run.partition.max_boundary_gap, 1e-3) << model;
    // The points left out of their boundary lines (their nearest point on the generator
    // jumped far away) count as off too.
    int off = c.run.partition.off_feet;
    for (const auto& bl : c.run.partition.boundary_lines) {
      if (bl.streamline < 0) continue;
      const auto& s = net.streamlines[bl.streamline];
      ASSERT_EQ(bl.index.size(), bl.points.size());
      for (size_t k = 0; k < bl.points.size(); ++k) {
        const size_t i = bl.index[k];
        const double d = (bl.points[k] - s.polyline[i]).norm();
        off += i + 1 == s.polyline.size() && s.end == LineEnd::Boundary
                   ? d > 0.25 * mo.spacing
                   : std::abs(d - s.radius[i]) > 0.02 * s.radius[i] + 0.1 * mo.spacing;
      }
    }
    std::cout << model << ": " << off << " boundary-line points off\n";
    EXPECT_LE(off, most) << model;
  }
}

// The generic HexMe models outside network_inputs() (a few of their boundary-line points are
// off, above) close too: their partition surfaces end on the boundary or on each other, and meet
// only along shared lines. This was a ratchet while they were worked on: in session 11 s10o
// had 2.09 diagonals of open border and 8 crossing pairs, s14o 1.61 and 4, i10o 1.63 and 10.
// i10o closed once its entering lines were met by streamlines and carried on across seams, its
// carried lines' transitions closed, closed pieces went on across seams onto the generator
// closing them, pieces crossed the seams where one smooth sheet changes generator without a
// medial edge, and pieces setting off along a seam kept to the generators shared across it.
// s14o closed once a piece reaching a seam stopped joining one of another partition surface
// that entered the next sheet across another medial edge, and a piece running along an earlier
// one all the way added no strips where that one has them. s10o closed once its medial object
// had no sheets between a generator and one in its closure, the continuations at a seam point
// went to their piece's moved foot, pieces running into a concave edge's end stopped there, and
// a piece along a seam had the points where others crossed it (0 and 3); its last crossings
// went once traces reaching a tangent seam went on there rather than from a medial edge 0.9
// away, and a singular point 0.08 from such a seam was dropped as a border point.
TEST(PartitionOpenBorder, CurvedHexMeModelsCloseWithoutCrossings) {
  for (const std::string model : {"s10o_cyl_cutsphere.step", "s14o_cube_corner_sub_sphere.step", "i10o_simp.step"}) {
    const auto& run = network_run(test::model_path("hexme/" + model)).run;
    const auto& p = run.partition;
    EXPECT_EQ(p.open.length, 0) << model << ": surface " << p.open.worst_surface << " ends " << p.open.worst
                                << " inside at " << p.open.worst_at.transpose();
    EXPECT_TRUE(p.crossings.empty()) << model << ": " << p.crossings.size() << " crossing pairs";
    // Two pieces tracing one medial line towards each other (i10o's rib top) give it one strip
    // per generator, not two in one place (which had also hidden open border: each covered
    // the other's end segments). s10o had two until its traces stopped turning along the
    // sides of the wedge's quarter: a line going round the cylinder's axis came back along
    // its own first piece on the next sheet.
    for (const auto& pair : coincident_strips(p, 1e-4 * run.fields.medial.boundary.diagonal))
      ADD_FAILURE() << model << ": two strips in one place: " << pair;
  }
}

// A sheet may go on smoothly into another one where the nearest boundary entity changes: on
// i10o's plate (8 thick) the top face z = 0 ends at its concave edge under the rib, and the
// sheet between the plate's faces goes on into the one between the bottom and the rib's slope.
// The medial stage keeps no medial edge there: a piece reaching such a border goes on into the
// sheet continuing its own, where it reached it (its continuation starts within a mesh edge of
// the piece's end). Every piece that ends on the boundary ends at it. (Until the traces
// stopped jumping to a medial edge farther away, two of i10o's pieces also crossed such
// borders next to the boundary, where its plate's face y = 0 ends at the half-disc's cylinder;
// no model's piece now comes there.)
TEST(NetworkSeams, SmoothSheetsMeetingWithoutAMedialEdgeAreCrossed) {
  for (const std::string model : {"i10o_simp.step", "s10o_cyl_cutsphere.step"}) {
    const auto& c = network_run(test::model_path("hexme/" + model));
    const auto& net = c.run.network;
    const auto& mo = c.run.fields.medial.medial;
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
      for (int ch : sl.children) {
        const auto& child = net.streamlines[ch];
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
  const auto& c = network_run(test::model_path("hexme/i10o_simp.step"));
  const auto& net = c.run.network;
  const auto& mo = c.run.fields.medial.medial;
  const auto& b = c.run.fields.medial.boundary;
  ASSERT_FALSE(net.closed.empty());
  int carried = 0;
  for (const auto& [p, g] : net.closed) {
    const auto& sl = net.streamlines[p];
    EXPECT_TRUE(std::binary_search(sl.associated.begin(), sl.associated.end(), g)) << "piece " << p;
    for (int ch : sl.children) {
      const auto& assoc = net.streamlines[ch].associated;
      carried += std::find(assoc.begin(), assoc.end(), g) != assoc.end();
    }
  }
  EXPECT_GT(carried, 0);
  EXPECT_GE(c.run.partition.closing_strips, static_cast<int>(net.closed.size()));
  // The same network traced without the closer: closing strips only, nothing carried on.
  const auto plain = network::trace_network(mo, c.run.fields.crossfield, c.run.fields.singularities, b, *c.exact);
  EXPECT_TRUE(plain.closed.empty());
  const auto part = partition::build_partition(mo, c.run.fields.singularities, plain, b, *c.exact);
  EXPECT_GT(part.open.length, 2 * c.run.partition.open.length);
}

// A sheet between a face and a concave edge that ends on it runs into the edge's end, a vertex
// of the solid on both generators, where their feet do not meet along a convex edge. A piece
// ending on the boundary within two spacings of such a vertex ends at it (its strips then end
// on the boundary: s10o's last open border, 0.2 long, was the end segment of a piece stopped
// 0.2 short of where the wedge's edge z = 5 meets the cylinder). That piece, and one of i10o's
// that ended at such a vertex, came there after a trace had jumped to a medial edge farther
// away than the seam it reached; since traces go on where they reach a seam, no piece of these
// models runs into such a vertex, and none ends near one.
TEST(NetworkEnds, PiecesRunningIntoAConcaveEdgesEndStopAtIt) {
  for (const char* model : {"s10o_cyl_cutsphere.step", "s14o_cube_corner_sub_sphere.step", "i10o_simp.step"}) {
    const auto& c = network_run(test::model_path(std::string("hexme/") + model));
    const auto& mo = c.run.fields.medial.medial;
    const auto& b = c.run.fields.medial.boundary;
    const double on = 1e-9 * b.diagonal;
    int at_corner = 0;
    for (const auto& sl : c.run.network.streamlines) {
      if (sl.end != LineEnd::Boundary || sl.edge >= 0 || sl.polyline.size() < 2) continue;
      const auto gens = mo.surfaces[sl.surface.index()].generators;
      const Eigen::Vector3d x = sl.polyline.back();
      for (const auto& v : b.vertices) {
        const double d = (v.point - x).norm();
        if (d >= 2 * mo.spacing) continue;
        bool shared = true;
        for (int g : gens) {
          const auto f = network::closest_on_generator(mo.generators[g], b, *c.exact, v.point);
          shared = shared && f && (*f - v.point).norm() <= on;
        }
        if (!shared) continue;
        if (d < on) {
          ++at_corner;
          continue;
        }
        // Where the two feet meet along a convex edge the piece ends there instead.
        const auto f0 = network::closest_on_generator(mo.generators[gens[0]], b, *c.exact, x);
        const auto f1 = network::closest_on_generator(mo.generators[gens[1]], b, *c.exact, x);
        EXPECT_TRUE(f0 && f1 && (*f0 - *f1).norm() < 0.5 * mo.spacing)
            << model << ": piece ends " << d << " from a vertex on both its generators";
      }
    }
    std::cout << model << ": " << at_corner << " pieces end at a vertex on both their generators\n";
  }
}

// At a seam a piece and its continuation may run to a face and to a concave edge bounding it,
// whose feet from the seam point nearly agree (the medial edge's sample lies a little off the
// true seam). The face's foot then moves onto the edge's, so that the two strips' end segments
// there are one and leave no wedge open: on s10o and i10o no such pair of feet stays apart.
TEST(PartitionSeams, NearlyAgreeingFeetOfAFaceAndItsEdgeAreOne) {
  for (const char* model : {"s10o_cyl_cutsphere.step", "i10o_simp.step"}) {
    const auto& c = network_run(test::model_path(std::string("hexme/") + model));
    const auto& net = c.run.network;
    const auto& mo = c.run.fields.medial.medial;
    const auto& b = c.run.fields.medial.boundary;
    // Per piece: its boundary lines' first and last feet, by generator (its own generators:
    // closing strips, decided later, are not matched at seams).
    std::map<std::pair<int, int>, std::pair<Eigen::Vector3d, Eigen::Vector3d>> ends;
    for (const auto& bl : c.run.partition.boundary_lines) {
      if (bl.streamline < 0 || bl.points.empty()) continue;
      const auto& sl = net.streamlines[bl.streamline];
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
      const auto& sl = net.streamlines[key.first];
      if (sl.end != LineEnd::MedialEdge) continue;
      std::vector<Eigen::Vector3d> near;
      for (int ch : sl.children)
        for (const auto& [key2, fc] : ends) {
          if (key2.first != ch) continue;
          const auto& assoc = net.streamlines[ch].associated;
          if (std::count(assoc.begin(), assoc.end(), key.second) ||
              std::count(sl.associated.begin(), sl.associated.end(), key2.second))
            continue;
          if ((fp.second - fc.first).norm() >= 0.25 * sl.radius.back()) continue;
          const auto back = network::closest_on_generator(mo.generators[key.second], b, *c.exact, fc.first);
          if (back && (*back - fc.first).norm() <= same) near.push_back(fc.first);
        }
      // And every continuation's foot near it that could lie there (the piece's foot is on
      // the closure of its generator) does: with several continuations, each goes to the
      // one foot (s10o: the corner at the end of the wedge's axis edge, where a foot on the
      // face along that edge had stayed 0.28 up it, leaving a wedge 2.5 long open).
      for (int ch : sl.children)
        for (const auto& [key2, fc] : ends) {
          if (key2.first != ch || std::count(sl.associated.begin(), sl.associated.end(), key2.second)) continue;
          if ((fp.second - fc.first).norm() >= 0.25 * sl.radius.back()) continue;
          const auto there = network::closest_on_generator(mo.generators[key2.second], b, *c.exact, fp.second);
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

// A piece running along a seam has, as points of its line, the points where other pieces
// crossed that seam (their ends there): their partition surfaces then meet along the segments
// from that point to its feet, which both have. On s10o the line along the arc z = 2.5 under
// the wedge and the streamline crossing the arc halfway had strips crossing each other's
// triangles there (a crossing pair). That line came from a trace that had jumped to the arc
// from the side of the wedge's quarter it reached; now only s14o has lines along a seam that
// others cross.
TEST(NetworkSeams, LinesAlongASeamHaveItsCrossingPoints) {
  int shared = 0;
  for (const char* model : {"s10o_cyl_cutsphere.step", "s14o_cube_corner_sub_sphere.step", "i10o_simp.step"}) {
    const auto& c = network_run(test::model_path(std::string("hexme/") + model));
    const auto& net = c.run.network;
    const auto& mo = c.run.fields.medial.medial;
    for (const auto& along : net.streamlines) {
      if (!along.along_seam || along.parent < 0 || along.polyline.size() < 2) continue;
      const int seam = net.streamlines[along.parent].end_target;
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
// side went on from the nearest medial edge within half a ball radius instead (the arc, 0.9
// away), and the line turned along the side to it: two of the three separatrices ended on the
// arc, and one's partition surface crossed the plane y = 0's. They go on where they reach the
// side, into the sheet continuing theirs.
TEST(NetworkSeams, TracesReachingATangentSeamCrossItThere) {
  const auto& c = network_run(test::model_path("hexme/s10o_cyl_cutsphere.step"));
  const auto& net = c.run.network;
  const auto& mo = c.run.fields.medial.medial;
  const auto& lines = c.run.fields.singularities.lines;
  int line = -1;
  for (size_t l = 0; l < lines.size(); ++l) {
    const Eigen::Vector3d x = singular_point(lines[l]);
    if (lines[l].type == network::SingularityType::Type2 && std::abs(x.z() - 2.5) < 0.1 && x.x() > 0.5 && x.y() > 0.5)
      line = static_cast<int>(l);
  }
  ASSERT_GE(line, 0);
  int on_arc = 0, on_side = 0;
  for (const auto& s : net.streamlines) {
    if (s.parent >= 0 || s.singularity != line) continue;
    const Eigen::Vector3d x = s.polyline.back();
    if (std::abs(std::hypot(x.x(), x.y()) - 2.5) < mo.spacing) {
      ++on_arc;
    } else if (std::min(std::abs(x.x()), std::abs(x.y())) < 0.5 * mo.spacing) {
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

// A piece counted on an earlier piece's medial line (Partition::same_line: no strips of its own
// onto the generators that one has) runs along it, not into it. A piece shorter than the join
// distance that runs straight into another line (a T-junction) lies within a third of its ball
// radius of that line all the way too: counted on it, it would lose its strips and leave the
// other partition surfaces' ends there open (while s10o's traces were being mended, one 0.5
// long did, and left 0.16 diagonals open).
TEST(PartitionSameLine, PiecesOnAnEarlierLineRunAlongIt) {
  std::vector<std::string> inputs = network_inputs();
  for (const char* m : {"s10o_cyl_cutsphere.step", "i10o_simp.step"}) inputs.push_back(test::model_path(std::string("hexme/") + m));
  size_t pairs = 0;
  for (const auto& in : inputs) {
    const auto& run = network_run(in).run;
    for (const auto& [piece, earlier] : run.partition.same_line) {
      const auto& a = run.network.streamlines[piece].polyline;
      const auto& b = run.network.streamlines[earlier].polyline;
      ASSERT_GE(a.size(), 2u);
      // The direction of b where it passes nearest a's middle.
      const Eigen::Vector3d mid = a[a.size() / 2];
      double best = 1e300;
      Eigen::Vector3d tangent = Eigen::Vector3d::Zero();
      for (size_t k = 0; k + 1 < b.size(); ++k) {
        const Eigen::Vector3d e = b[k + 1] - b[k];
        const double t = std::clamp((mid - b[k]).dot(e) / std::max(e.squaredNorm(), 1e-300), 0.0, 1.0);
        if ((b[k] + t * e - mid).norm() < best) best = (b[k] + t * e - mid).norm(), tangent = e.normalized();
      }
      const Eigen::Vector3d chord = (a.back() - a.front()).normalized();
      EXPECT_GT(std::abs(chord.dot(tangent)), std::cos(std::acos(-1.0) / 4))
          << in << ": piece " << piece << " counted on piece " << earlier << "'s line";
      ++pairs;
    }
    if (in.find("s10o") != std::string::npos) {
      EXPECT_EQ(run.partition.open.length, 0);
    }
  }
  EXPECT_GT(pairs, 0u);  // s14o's separatrices along one piece, and the retraced twins
}

// The foot of a point on a face generator is the face's nearest point. Where the nearest point
// of the face's surface lies just outside its trimmed domain (on its border), the projection
// finds another extremum inside it: from s10o's sheets near z = 5, the sphere's far side,
// 7.8 away instead of 2.2. Such a point's foot is on the face's border, so no point of its
// edges may be nearer than the foot.
TEST(NetworkLookup, FootOnAFaceIsItsNearestPoint) {
  const auto& c = network_run(test::model_path("hexme/s10o_cyl_cutsphere.step"));
  const auto& mo = c.run.fields.medial.medial;
  const auto& b = c.run.fields.medial.boundary;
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
// seam point), not onto its sheet's other generator unless touched there. On i10o the two
// lines up the slope face x–z used to turn along the seam over the hole, and the piece along
// it took the other slope face too: a strip 18 units long whose ends nothing covered, i10o's
// whole open border (0.088 diagonals). (They turned there because their traces had jumped to
// that medial edge from the seam they reached, 2.9 and 2.5 away; they now cross that seam, and
// only s14o has pieces along a seam.) i10o's partition surfaces close, with no crossing.
TEST(NetworkSeams, PiecesAlongASeamFollowItTogether) {
  int along = 0;
  for (const char* model : {"i10o_simp.step", "s14o_cube_corner_sub_sphere.step", "s10o_cyl_cutsphere.step"}) {
    const auto& c = network_run(test::model_path(std::string("hexme/") + model));
    const auto& net = c.run.network;
    const auto& mo = c.run.fields.medial.medial;
    EXPECT_EQ(c.run.partition.open.length, 0) << model;
    EXPECT_EQ(c.run.partition.crossings.size(), 0u) << model;
    for (const auto& s : net.streamlines) {
      if (!s.along_seam) continue;
      ++along;
      const auto& start = s.polyline.front();
      for (int g : s.associated) {
        const auto foot = network::closest_on_generator(mo.generators[g], c.run.fields.medial.boundary, *c.exact, start);
        ASSERT_TRUE(foot.has_value());
        EXPECT_NEAR((*foot - start).norm(), s.radius.front(), 0.05 * s.radius.front() + mo.spacing) << model;
      }
    }
  }
  EXPECT_GT(along, 0);
  // Not one sampling's luck (seeds 2–4 close too; seed 2 tested).
  app::NetworkOptions opt;
  opt.fields.medial.check_stride = 50;
  opt.fields.medial.medial.seed = 2;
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
  const auto& c = network_run(test::model_path("hexme/i10o_simp.step"));
  const auto& sing = c.run.fields.singularities;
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
  std::set<int> entering_partitions;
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

// Paper Fig. 26: the thin half-disc plate's two negative singularities, 3 streamlines each; one
// separatrix joins them, the other four reach the boundary: the mid-surface is cut into three
// quadrilateral regions.
TEST(NetworkPaperCases, HalfDiscTwoNegativesJoinedByOneSeparatrix) {
  const auto& c = network_run("builtin:half_disc");
  const auto& net = c.run.network;
  const auto& sing = c.run.fields.singularities;
  ASSERT_EQ(sing.lines.size(), 2u);
  EXPECT_EQ(net.fallback_seeds, 0);
  int joining = 0, to_boundary = 0;
  for (size_t l = 0; l < 2; ++l) {
    ASSERT_EQ(net.roots[l].size(), 3u);
    for (int r : net.roots[l]) {
      const auto& s = net.streamlines[r];
      const bool joins_other = (s.end == LineEnd::Singularity && s.end_target == 1 - static_cast<int>(l)) ||
                               (s.end == LineEnd::Streamline && net.streamlines[s.end_target].singularity == 1 - static_cast<int>(l));
      if (joins_other) {
        ++joining;
        continue;
      }
      bool all_boundary = true;
      for (int leaf : leaves(net, r)) all_boundary = all_boundary && net.streamlines[leaf].end == LineEnd::Boundary;
      to_boundary += all_boundary;
    }
  }
  EXPECT_EQ(joining, 2);  // the same separatrix, seen from both ends
  EXPECT_EQ(to_boundary, 4);
}

// Paper Figs. 31–34 in small: a square plate with a round boss. The plate's mid-surface has a
// hole under the boss; its cross field turns from the plate's sides to the concave circle at
// the boss's foot through four positive singularities, and the boss's own mid-surface has four
// negative ones. From each positive point one streamline heads for the boss: it crosses the
// concave circle's sheet, and where that sheet meets the boss's mid-surface it breaks in two,
// one piece going on across the hole, the other running up the sheet of the boss's side and
// top to the boundary. Across the hole it goes through the square of the boss's four negative
// points (its two sides crossed, not ended on: no T-junction in the middle of a block face)
// and meets the line from the opposite positive point. The partition surfaces close.
TEST(NetworkPaperCases, BossStreamlinesCrossTheConcaveCircleAndTheHole) {
  const auto& c = network_run("builtin:plate_cyl_boss");
  const auto& net = c.run.network;
  const auto& mo = c.run.fields.medial.medial;
  const auto& sing = c.run.fields.singularities;
  std::set<int> plate, boss;
  for (const auto& l : sing.lines) {
    ASSERT_EQ(l.type, network::SingularityType::Type2);
    (l.positive() ? plate : boss).insert(l.surface.value);
  }
  ASSERT_EQ(sing.positive, 4);
  ASSERT_EQ(sing.negative, 4);
  ASSERT_EQ(plate.size(), 1u);
  ASSERT_EQ(boss.size(), 1u);
  const int boss_sheet = *boss.begin();
  auto has_concave_generator = [&](int surface) {
    for (int g : mo.surfaces[surface].generators)
      if (mo.generators[g].kind == EntityKind::Edge) return true;
    return false;
  };
  for (size_t l = 0; l < sing.lines.size(); ++l) {
    if (!sing.lines[l].positive()) continue;
    int across = 0;
    for (int r : net.roots[l]) {
      // Follow the root's pieces to the one on the boss's mid-surface, if any.
      std::vector<int> path{r};
      std::function<bool(int)> reach = [&](int p) {
        if (net.streamlines[p].surface.value == boss_sheet) return true;
        for (int ch : net.streamlines[p].children) {
          path.push_back(ch);
          if (reach(ch)) return true;
          path.pop_back();
        }
        return false;
      };
      if (!reach(r)) continue;
      ++across;
      ASSERT_GE(path.size(), 3u) << "line " << l;
      EXPECT_TRUE(has_concave_generator(net.streamlines[path[path.size() - 2]].surface.value)) << "line " << l;
      // Across the hole: it meets the line from the opposite positive point, the two lines
      // one traced from each end (the later takes the earlier's points).
      const int last_piece = path.back();
      const auto& last = net.streamlines[last_piece];
      ASSERT_EQ(last.end, LineEnd::Streamline) << "line " << l;
      const int target = net.streamlines[last.end_target].singularity;
      ASSERT_TRUE(sing.lines.at(target).positive()) << "line " << l;
      const Eigen::Vector3d here = sing.lines[l].polyline[1], there = sing.lines[target].polyline[1];
      EXPECT_LT((here.head<2>() + there.head<2>()).norm(), 0.05 * here.head<2>().norm())
          << "line " << l << ": the opposite point";
      // On the way, it crossed two sides of the negative points' square.
      int sides = 0;
      for (const auto& x : net.crossings) {
        if (x.piece != last_piece && x.piece != last.end_target) continue;
        if (x.other < 0 || net.streamlines[x.other].surface.value != boss_sheet) continue;
        const auto& side = net.streamlines[x.other];
        if (side.parent < 0 && !sing.lines[side.singularity].positive() && side.end == LineEnd::Singularity) ++sides;
      }
      EXPECT_EQ(sides, 2) << "line " << l;
      // The break: the other piece from the same seam ends on the boundary.
      const auto& split = net.streamlines[path[path.size() - 2]];
      ASSERT_EQ(split.children.size(), 2u) << "line " << l;
      for (int ch : split.children) {
        if (ch == path.back()) continue;
        for (int leaf : leaves(net, ch)) EXPECT_EQ(net.streamlines[leaf].end, LineEnd::Boundary) << "line " << l;
      }
    }
    EXPECT_EQ(across, 1) << "line " << l;
  }
  EXPECT_EQ(c.run.partition.open.length, 0);
  EXPECT_TRUE(c.run.partition.crossings.empty());
}

// Short prisms (plates): the partition surface of each streamline is the rectangle from the
// singular point to a side face across the thickness: inradius × thickness.
TEST(NetworkPaperCases, PlatePartitionSurfacesAreInradiusByThickness) {
  for (int n : {3, 5}) {
    const std::string spec = "builtin:short_prism:n=" + std::to_string(n);
    const auto& c = network_run(spec);
    const auto& net = c.run.network;
    EXPECT_EQ(net.fallback_seeds, 0) << spec;
    ASSERT_EQ(static_cast<int>(net.roots.at(0).size()), n == 3 ? 3 : 5) << spec;
    const double inradius = 2 * std::cos(M_PI / n), thickness = 0.4;  // builtin defaults: radius 2, length 0.4
    for (int r : net.roots[0]) {
      const auto& ps = c.run.partition.surfaces.at(net.streamlines[r].partition);
      EXPECT_NEAR(ps.area, inradius * thickness, 0.03 * inradius * thickness) << spec;
      for (int leaf : leaves(net, r)) EXPECT_EQ(net.streamlines[leaf].end, LineEnd::Boundary) << spec;
    }
  }
}

// Long prisms: the Type-1 line on the axis has 3 (5) streamlines at each end, and the partition
// surface towards each side face is the rectangle axis → side face over the whole length.
TEST(NetworkPaperCases, LongPrismPartitionSurfacesSpanTheLength) {
  for (int n : {3, 5}) {
    const std::string spec = "builtin:long_prism:n=" + std::to_string(n);
    const auto& c = network_run(spec);
    const auto& net = c.run.network;
    const auto& sing = c.run.fields.singularities;
    ASSERT_EQ(sing.lines.size(), 1u) << spec;
    EXPECT_EQ(net.seeded_ends[0], 2) << spec;
    EXPECT_EQ(static_cast<int>(net.roots[0].size()), 2 * n) << spec;
    ASSERT_EQ(static_cast<int>(net.line_partitions[0].size()), n) << spec;
    const double inradius = std::cos(M_PI / n), length = 6;  // builtin defaults: radius 1, length 6
    for (const auto& [g, pid] : net.line_partitions[0]) {
      const auto& ps = c.run.partition.surfaces.at(pid);
      EXPECT_NEAR(ps.area, inradius * length, 0.03 * inradius * length) << spec << " generator " << g;
    }
  }
}

// The crossing check itself: two perpendicular strips through each other cross; two that meet
// along a shared line, or touch at an edge, do not.
TEST(PartitionCrossings, PiercingCountsSharedLinesDoNot) {
  auto strip = [](int id, Eigen::Vector3d a0, Eigen::Vector3d a1, Eigen::Vector3d b0, Eigen::Vector3d b1) {
    partition::PartitionSurface ps;
    ps.id = id;
    ps.points = {a0, a1, b1, b0};
    ps.triangles = {{0, 1, 2}, {0, 2, 3}};
    return ps;
  };
  using V = Eigen::Vector3d;
  const auto xz = strip(0, V(-1, 0, -1), V(1, 0, -1), V(-1, 0, 1), V(1, 0, 1));    // the plane y = 0
  const auto yz = strip(1, V(0.1, -1, -0.7), V(0.1, 1.5, -0.7), V(0.1, -1, 0.6), V(0.1, 1.5, 0.6));  // through it
  const auto half = strip(2, V(0, 0, -1), V(0, 1, -1), V(0, 0, 1), V(0, 1, 1));   // x = 0, from y = 0 on
  const auto beside = strip(3, V(2, 0, -1), V(3, 0, -1), V(2, 0, 1), V(3, 0, 1));  // apart
  EXPECT_EQ(partition::find_crossings({xz, yz}, 0.5).size(), 1u);
  EXPECT_EQ(partition::find_crossings({xz, half}, 0.5).size(), 0u);   // meets y = 0 along its edge
  EXPECT_EQ(partition::find_crossings({yz, beside}, 0.5).size(), 0u);
  EXPECT_EQ(partition::find_crossings({xz, beside}, 0.5).size(), 0u);
}

// Streamlines that meet across go through each other: the crossing point is a point of both
// polylines (so their partition strips share the ruling there), the two meet at more than 45°
// there, and the plate with holes, whose separatrices run into each other, has such points.
TEST(NetworkPaperCases, CrossingStreamlinesShareTheirCrossingPoint) {
  for (const char* spec : {"builtin:plate_holes", "builtin:half_disc", "builtin:disc"}) {
    const auto& net = network_run(spec).run.network;
    if (std::string(spec) == "builtin:plate_holes") {
      EXPECT_FALSE(net.crossings.empty()) << spec;
    }
    for (const auto& c : net.crossings) {
      std::array<Eigen::Vector3d, 2> tangent;
      for (int side = 0; side < 2; ++side) {
        const auto& pl = net.streamlines.at(side == 0 ? c.piece : c.other).polyline;
        const auto it = std::find(pl.begin(), pl.end(), c.x);
        ASSERT_NE(it, pl.end()) << spec << ": the crossing is not a point of piece " << (side ? c.other : c.piece);
        const size_t k = it - pl.begin();
        ASSERT_TRUE(k > 0 && k + 1 < pl.size()) << spec << ": a crossing at the end of a piece";
        tangent[side] = (pl[k + 1] - pl[k - 1]).normalized();
      }
      EXPECT_LT(std::abs(tangent[0].dot(tangent[1])), std::cos(M_PI / 6)) << spec << " at " << c.x.transpose();
    }
  }
}

// On the paper's cases the partition surfaces meet only along shared lines.
TEST(NetworkPaperCases, PartitionSurfacesDoNotCross) {
  for (const char* spec : {"builtin:short_prism", "builtin:short_prism:n=5", "builtin:long_prism",
                           "builtin:long_prism:n=5", "builtin:half_disc", "builtin:disc", "builtin:plate_holes"}) {
    const auto& c = network_run(spec);
    EXPECT_TRUE(c.run.partition.crossings.empty()) << spec << ": " << c.run.partition.crossings.size() << " pairs";
  }
}

// s05o, a cube with a dome on its face y = 1, is symmetric under quarter turns about the
// dome's axis. Its cross fields had three positive points, each within half a spacing of the
// medial edge running from the centre to one of the top corners (the fourth corner had none):
// points of the sheet's first ring of triangles, where the field is that of the border's
// frames. Their streamlines ran into the edge at once and their partition surfaces crossed
// (4 pairs). They are dropped as border points: what is left is symmetric, and no partition
// surface crosses another.
TEST(NetworkSingularities, PointsOnASheetBorderAreDropped) {
  const auto& c = network_run(test::model_path("hexme/s05o_cube_sphere.step"));
  const auto& sing = c.run.fields.singularities;
  const auto& mo = c.run.fields.medial.medial;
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

// Nor is a singular point within that distance of a border of its sheet that is no medial edge
// (where the sheet goes on tangentially into another, away from the boundary): s10o had a
// positive point 0.08 from where its sheet of the sphere and the wedge's face x = 0 meets the
// one of the sphere and the wedge's axis edge (y = 0), next to where the sheets around the
// wedge's corner all meet. Three of its five separatrices reached that seam within 0.16 and
// their partition surfaces crossed each other (2 pairs).
TEST(NetworkSingularities, NoPointOnASheetBorderWithoutAMedialEdge) {
  std::vector<std::string> inputs = network_inputs();
  for (const char* m : {"s10o_cyl_cutsphere.step", "i10o_simp.step"}) inputs.push_back(test::model_path(std::string("hexme/") + m));
  const double within = network::SingularityParams{}.border_distance;
  for (const auto& in : inputs) {
    const auto& c = network_run(in);
    const auto& mo = c.run.fields.medial.medial;
    for (const auto& l : c.run.fields.singularities.lines) {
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
  const auto& s10o = network_run(test::model_path("hexme/s10o_cyl_cutsphere.step")).run;
  EXPECT_GT(s10o.fields.singularities.border_points, 0);
  EXPECT_TRUE(s10o.partition.crossings.empty());
}

// The open-border measure: a strip whose medial line is in the air is open along it; a second
// strip from the same line to the other side closes that line; their end segments are open
// unless they lie on the boundary (here the box's side faces).
TEST(PartitionOpenBorder, StripsEndingInsideTheSolidAreOpen) {
  const auto& c = network_run("builtin:box:lx=6,ly=4,lz=2");  // |x| ≤ 3, |y| ≤ 2, |z| ≤ 1
  using V = Eigen::Vector3d;
  auto surface = [](int id, double x0, double x1, double zfoot) {
    partition::PartitionSurface ps;
    ps.id = id;
    partition::Strip st;
    for (int i = 0; i <= 8; ++i) {
      const double x = x0 + (x1 - x0) * i / 8;
      st.line.push_back(V(x, 0, 0));
      st.feet.push_back(V(x, 0, zfoot));
    }
    ps.strips.push_back(st);
    return ps;
  };
  const double tol = 1e-6, cell = 0.5;
  const auto up = surface(0, -3, 3, 1), down = surface(1, -3, 3, -1);
  const auto alone = partition::open_border({up}, *c.exact, tol, cell);
  EXPECT_NEAR(alone.length, 6, 1e-9);  // its medial line, x from -3 to 3 at z = 0
  EXPECT_EQ(alone.worst_surface, 0);
  EXPECT_NEAR(alone.worst, 1, 1e-9);    // the middle of the line is 1 from the top and bottom
  EXPECT_EQ(partition::open_border({up, down}, *c.exact, tol, cell).length, 0);
  const auto shorter = partition::open_border({surface(0, -1, 1, 1), surface(1, -1, 1, -1)}, *c.exact, tol, cell);
  EXPECT_NEAR(shorter.length, 4, 1e-9);  // the four end segments at x = ±1
}

// Partition surfaces of the paper's cases and of the models the medial route decomposes end on
// the boundary or on another partition surface (partition.open_border = 0): together they can
// cut the solid into closed regions.
TEST(PartitionOpenBorder, PartitionSurfacesEndOnTheBoundaryOrEachOther) {
  std::vector<std::string> inputs;
  for (const auto& s : test::builtin_specs())
    inputs.push_back(s);
  for (const char* m : {"s01o_cube.step", "s02o_prism.step", "s03o_pentagon.step", "s04o_tetrahedron.step",
                        "s06o_dodecahedron.step"})
    inputs.push_back(test::model_path(std::string("hexme/") + m));
  for (const auto& in : inputs) {
    const auto& open = network_run(in).run.partition.open;
    EXPECT_EQ(open.length, 0) << in << ": surface " << open.worst_surface << " ends " << open.worst << " inside at "
                              << open.worst_at.transpose();
  }
  // Nor does any continuation set off along the seam it crosses (only i10o, s10o and s14o have
  // such: see NetworkSeams.PiecesAlongASeamFollowItTogether).
  for (const auto& in : inputs) {
    const auto& pieces = network_run(in).run.network.streamlines;
    EXPECT_EQ(std::count_if(pieces.begin(), pieces.end(), [](const auto& p) { return p.along_seam; }), 0) << in;
  }
  // None of those but the flip prism (below) needed a closing strip (a piece projected onto its
  // sheet's second generator because nothing else went on from its medial line).
  for (const auto& in : inputs) {
    if (in != "builtin:flip_prism") {
      EXPECT_EQ(network_run(in).run.partition.closing_strips, 0) << in;
    }
  }
  // The flip prism: its positive Type-1 line runs up the axis, then enters the sheet of the
  // corner whose angle opens past 45° and runs to that corner edge. The line's strips towards
  // the two faces of that sheet go on along the entering line's; the one towards the third
  // face is closed by streamlines from the transition across the two other sheets (and their
  // closing strips): together a cut through the whole section there, where the blocks around
  // the axis change their layout. Its flat triangles add up to the section's area at that
  // height (the twisted face is ruled between the end edges B0C0 and B1C1, so the apex C moves
  // linearly from C0 to C1 and the section with base AB = 2 has area C_y).
  const auto& flip_run = network_run("builtin:flip_prism");
  const auto& flip = flip_run.run.partition;
  EXPECT_EQ(flip.open.length, 0);
  const network::SingularityLine* carried = nullptr;
  for (const auto& l : flip_run.run.fields.singularities.lines)
    if (l.type == network::SingularityType::Type1 && !l.surface.valid()) carried = &l;
  ASSERT_NE(carried, nullptr);
  const double z_t = carried->polyline.back().z();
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
  EXPECT_NEAR(flat, section, 0.05 * section);
  int from_transition = 0;
  for (const auto& sl : flip_run.run.network.streamlines)
    from_transition += sl.parent < 0 && (sl.polyline.front() - carried->polyline.back()).norm() < 1e-9;
  EXPECT_EQ(from_transition, 2);  // one on each other sheet holding the third face
  EXPECT_GT(flip.closing_strips, 0);
  for (const auto& in : inputs) EXPECT_TRUE(network_run(in).run.partition.open.segments.empty()) << in;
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
  const auto& c = network_run("builtin:flip_prism");
  const auto& net = c.run.network;
  const auto& part = c.run.partition;
  const auto& sing = c.run.fields.singularities;
  const auto& mo = c.run.fields.medial.medial;
  const double diag = c.run.fields.medial.boundary.diagonal;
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
    const auto& ps = part.surfaces[sp.partition];
    ASSERT_EQ(ps.strips.size(), 2u);  // the sheet, and its bottom root's strip onto the end face
    EXPECT_LT(distance(ps, mid), 1e-6 * diag);
    // It runs to corner edge A (x = y = 0) or B (x = 2, y = 0) at that height.
    const double da = distance(ps, {0, 0, mid.z()}), db = distance(ps, {2, 0, mid.z()});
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
          const auto f0 = network::closest_on_generator(mo.generators[gs[0]], c.run.fields.medial.boundary, *c.exact, x);
          const auto f1 = network::closest_on_generator(mo.generators[gs[1]], c.run.fields.medial.boundary, *c.exact, x);
          ASSERT_TRUE(f0 && f1);
          off = std::max(off, std::abs((*f0 - x).norm() - (*f1 - x).norm()));
        }
    }
    EXPECT_GE(off, 0);
    EXPECT_LT(off, 1e-3 * diag) << "sheet " << sp.surface.value;
    // Bounded at the bottom vertex by a root along the sheet's medial edge to the end face's corner.
    ASSERT_GE(sp.piece[0], 0);
    const auto& root = net.streamlines[sp.piece[0]];
    EXPECT_EQ(root.parent, -1);
    EXPECT_GE(root.edge, 0);
    EXPECT_EQ(root.end, LineEnd::Boundary);
    EXPECT_EQ(root.partition, sp.partition);
    EXPECT_LT((root.polyline.front() - axis.front()).norm(), 1e-9 * diag);
    EXPECT_LT(std::min(root.polyline.back().norm(), (root.polyline.back() - Eigen::Vector3d(2, 0, 0)).norm()), 1e-9 * diag);
    const auto& edge = mo.edges[root.edge];
    for (size_t k = 0; k < root.polyline.size(); ++k) {  // the medial edge's points: its balls touch the boundary
      EXPECT_NEAR(root.radius[k], c.exact->distance_to_boundary(root.polyline[k]), 1e-4 * diag) << k;
      if (k == 0 || k + 1 == root.polyline.size()) continue;  // the medial vertex, the solid's corner
      EXPECT_TRUE(std::any_of(edge.polyline.begin(), edge.polyline.end(),
                              [&](int p) { return mo.points[p].position == root.polyline[k]; })) << k;
    }
    EXPECT_NE(std::find(edge.surfaces.begin(), edge.surfaces.end(), sp.surface), edge.surfaces.end());
    // And at the top, where the line leaves the axis, by a streamline across it or the entering line.
    EXPECT_TRUE(sp.piece[1] >= 0 || sp.line[1] >= 0);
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
    for (const auto& sp : network_run(in).run.network.sheet_partitions) n += sp.size();
    EXPECT_EQ(n, 0u) << in;
  }
}

// The closure must not hang on one sampling: with other seeds (other boundary samples, so a
// different medial object to the last digits and beyond) the paper's plates, the bosses and
// the bracket still give networks with no dangling end whose partition surfaces close and do
// not cross.
TEST(PartitionOpenBorder, ClosesForOtherSamplingSeeds) {
  for (const char* model : {"builtin:plate_holes", "builtin:half_disc", "builtin:plate_boss", "builtin:disc_boss",
                            "builtin:plate_cyl_boss", "builtin:block_hole", "builtin:l_bracket"})
    for (unsigned seed : {2u, 3u}) {
      app::NetworkOptions opt;
      opt.fields.medial.check_stride = 50;
      opt.fields.medial.medial.seed = seed;
      const auto run = app::run_network(model, opt, {});
      EXPECT_EQ(run.network.dangling, 0) << model << " seed " << seed;
      EXPECT_EQ(run.partition.open.length, 0) << model << " seed " << seed << ": surface " << run.partition.open.worst_surface
                                               << " ends " << run.partition.open.worst << " inside";
      EXPECT_TRUE(run.partition.crossings.empty()) << model << " seed " << seed;
    }
}

// The network must not hang on the last digits of the input. Moved rigidly by a tiny rotation
// and shift (every coordinate of the medial object changes in its last digits, and ties in the
// Delaunay step break another way), each model keeps its singularities (type and index), the
// streamlines of each, no dangling end, and its open border and crossings where they were 0.
// The long prisms' and the round boss's junction frames are singular or nearly so: before the
// corner points were dropped, such motions gave them spurious Type-2 points there. On the plate
// with a round boss, the 1e-5 turn put a seam crossing's foot on a sliver, whose centroid sent
// the continuation the wrong way along the seam (2 units of open border) before the side was
// taken from the sheet's mesh around the foot.
TEST(NetworkRobustness, TinyRigidMotionsKeepTheNetwork) {
  namespace fs = std::filesystem;
  const fs::path dir = test::temp_path("moved");
  fs::create_directories(dir);
  struct Motion {
    Eigen::Vector3d axis;
    double angle;
    Eigen::Vector3d shift;
  };
  const std::vector<Motion> motions = {
      {{1, 2, 3}, 1e-9, {1e-9, -2e-9, 3e-9}}, {{-3, 1, 2}, 3e-8, {0, 0, 0}}, {{2, -1, 1}, 1e-5, {0.1, 0, 0}}};
  auto signature = [](const network::Singularities& s, const network::LineNetwork& net) {
    std::multiset<std::array<int, 3>> out;
    for (size_t l = 0; l < s.lines.size(); ++l)
      out.insert({static_cast<int>(s.lines[l].type), s.lines[l].index, static_cast<int>(net.roots[l].size())});
    return out;
  };
  int k = 0;
  for (const char* model : {"builtin:long_prism", "builtin:long_prism:n=5", "builtin:disc_boss", "builtin:half_disc",
                            "builtin:flip_prism", "builtin:plate_cyl_boss"}) {
    const auto& base = network_run(model).run;
    for (const Motion& m : motions) {
      const fs::path path = dir / ("moved" + std::to_string(k++) + ".brep");
      geometry::write_brep(geometry::moved(geometry::load_solid(model), m.axis.normalized(), m.angle, m.shift), path);
      app::NetworkOptions opt;
      opt.fields.medial.check_stride = 50;
      const auto run = app::run_network(path.string(), opt, {});
      std::ostringstream what;
      what << model << " turned by " << m.angle;
      EXPECT_EQ(signature(run.fields.singularities, run.network), signature(base.fields.singularities, base.network))
          << what.str();
      EXPECT_EQ(run.network.dangling, 0) << what.str();
      if (base.partition.open.length == 0) {
        EXPECT_EQ(run.partition.open.length, 0) << what.str();
      }
      if (base.partition.crossings.empty()) {
        EXPECT_TRUE(run.partition.crossings.empty()) << what.str();
      }
    }
  }
  fs::remove_all(dir);
}
