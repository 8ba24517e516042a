// The footprint triangulation on seeded random loop sets, half of them valid polygons with holes
// (meshed, covering their area exactly), half adversarial (crossing, touching, duplicated and
// near-duplicated points, collinear runs, slivers, pinches, non-finite points): never a crash,
// and whatever is returned as meshed has no inverted triangle and covers the loops' area.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <iostream>
#include <random>

#include "medial/medial_internal.h"

using namespace mhx::medial::detail;
using Loop = std::vector<Eigen::Vector2d>;

namespace {

double area_of(const Loop& l) {
  double a = 0;
  for (size_t i = 0; i < l.size(); ++i) {
    const auto& p = l[i];
    const auto& q = l[(i + 1) % l.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a / 2;
}

/// A star-shaped polygon around `c`, counter-clockwise: n points at jittered even angles (so
/// that every gap is under π and `c` is inside), radii in [r/2, r].
Loop star(std::mt19937& rng, Eigen::Vector2d c, double r, int n) {
  std::uniform_real_distribution<double> u(0, 1);
  Loop out;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * (i + 0.5 * u(rng)) / n;
    out.push_back(c + r * (0.5 + 0.5 * u(rng)) * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return out;
}

/// A valid loop set: an outer star polygon of radius 1 (scaled and moved) and up to three holes,
/// small stars well inside it and apart; some edges split by collinear points. Returns the
/// domain's area.
double valid_set(std::mt19937& rng, std::vector<Loop>& loops) {
  std::uniform_real_distribution<double> u(0, 1);
  const double scale = std::pow(10.0, 4 * u(rng) - 2);  // 0.01 .. 100
  const Eigen::Vector2d shift(1e3 * (u(rng) - 0.5), 1e3 * (u(rng) - 0.5));
  // Outer: a regular-ish polygon of five or more sides with radii in [0.9, 1] keeps the holes
  // (radius ≤ 0.1 at distance ≤ 0.48) inside it and apart from each other.
  Loop outer;
  const int n = 5 + static_cast<int>(20 * u(rng));
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * (i + 0.3 * u(rng)) / n;
    outer.emplace_back((0.9 + 0.1 * u(rng)) * std::cos(a), (0.9 + 0.1 * u(rng)) * std::sin(a));
  }
  loops = {outer};
  const int holes = static_cast<int>(4 * u(rng));
  const Eigen::Vector2d centres[3] = {{0.45, 0}, {-0.25, 0.4}, {-0.25, -0.4}};
  for (int k = 0; k < holes && k < 3; ++k) {
    Loop hole = star(rng, centres[k], 0.1, 3 + static_cast<int>(8 * u(rng)));
    std::reverse(hole.begin(), hole.end());
    loops.push_back(hole);
  }
  // Collinear runs: split a few edges of the outer loop into several points.
  if (u(rng) < 0.5) {
    Loop split;
    for (size_t i = 0; i < loops[0].size(); ++i) {
      const auto p = loops[0][i], q = loops[0][(i + 1) % loops[0].size()];
      split.push_back(p);
      if (i % 3 == 0)
        for (int k = 1; k < 4; ++k) split.push_back(p + (q - p) * k / 4.0);
    }
    loops[0] = split;
  }
  double area = 0;
  for (auto& l : loops) {
    for (auto& p : l) p = scale * p + shift;
    area += area_of(l);
  }
  return area;
}

/// An adversarial set: a valid one spoiled one of several ways.
void adversarial_set(std::mt19937& rng, std::vector<Loop>& loops) {
  std::uniform_real_distribution<double> u(0, 1);
  valid_set(rng, loops);
  Loop& l = loops[0];
  const size_t n = l.size();
  const size_t i = static_cast<size_t>(u(rng) * n) % n, j = (i + n / 2) % n;
  const double size = std::sqrt(std::abs(area_of(l)));
  switch (static_cast<int>(u(rng) * 10)) {
    case 0: std::swap(l[i], l[j]); break;                                  // self-crossing
    case 1: l.insert(l.begin() + i, l[i]); break;                          // duplicated point
    case 2: l.insert(l.begin() + i, l[i] + Eigen::Vector2d(1e-13, -1e-13) * size); break;  // near duplicate
    case 3: l[j] = l[i]; break;                                            // pinch: one point twice
    case 4:                                                                // a hole touching the outer loop
      if (loops.size() > 1) loops[1][0] = l[i];
      else loops.push_back({l[i], 0.5 * (l[i] + l[j]), 0.5 * (l[i] + l[(i + 1) % n])});
      break;
    case 5: loops.push_back(loops[0]); break;                              // the same loop twice
    case 6: loops = {{l[0], l[1], l[0] + 1e-12 * (l[1] - l[0]).unitOrthogonal() + 0.5 * (l[1] - l[0])}}; break;  // sliver
    case 7: loops = {{l[0], l[1], 2 * l[1] - l[0], 3 * l[1] - 2 * l[0]}}; break;  // all collinear
    case 8: l[i] = Eigen::Vector2d(std::nan(""), 0); break;                // not finite
    default: loops.push_back({l[i], l[j]}); break;                         // a two-point loop
  }
}

/// Checks a meshed result: counter-clockwise triangles and the given area covered.
void expect_covers(const Mesh2d& m, double area, const std::string& what) {
  double sum = 0;
  for (const auto& t : m.triangles) {
    const Eigen::Vector2d a = m.points[t[0]], b = m.points[t[1]], c = m.points[t[2]];
    const double twice = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
    EXPECT_GT(twice, 0) << what;
    sum += twice / 2;
  }
  EXPECT_NEAR(sum, area, 1e-6 * std::abs(area)) << what;
}

}  // namespace

TEST(Triangulate2d, ValidLoopSetsAreMeshedCoveringTheirArea) {
  std::map<Footprint, int> outcomes;
  for (unsigned seed = 0; seed < 500; ++seed) {
    std::mt19937 rng(seed);
    std::vector<Loop> loops;
    const double area = valid_set(rng, loops);
    const double h = std::sqrt(area) / (5 + seed % 20);
    Mesh2d m;
    const Footprint f = triangulate_loops_2d(loops, h, m);
    ++outcomes[f];
    if (f != Footprint::Meshed) {
      for (const auto& l : loops) {
        std::cerr << "loop";
        for (const auto& p : l) std::cerr << " (" << p.x() << "," << p.y() << ")";
        std::cerr << "\n";
      }
    }
    ASSERT_EQ(f, Footprint::Meshed) << "seed " << seed << ": " << to_string(f);
    expect_covers(m, area, "seed " + std::to_string(seed));
    for (size_t k = 0; k < m.points.size(); ++k) ASSERT_EQ(m.on_constraint.size(), m.points.size());
  }
  EXPECT_EQ(outcomes[Footprint::Meshed], 500);
}

TEST(Triangulate2d, AdversarialLoopSetsFailCleanlyOrMeshCorrectly) {
  std::map<Footprint, int> outcomes;
  for (unsigned seed = 0; seed < 600; ++seed) {
    std::mt19937 rng(100000 + seed);
    std::vector<Loop> loops;
    adversarial_set(rng, loops);
    Eigen::AlignedBox2d box;
    for (const auto& l : loops)
      for (const auto& p : l)
        if (p.allFinite()) box.extend(p);
    const double h = box.sizes().maxCoeff() / 12;
    Mesh2d m;
    const Footprint f = triangulate_loops_2d(loops, h, m);
    ++outcomes[f];
    if (f != Footprint::Meshed) {
      EXPECT_TRUE(m.triangles.empty()) << "seed " << seed;
      continue;
    }
    // Meshed after a repair: no inverted triangle, and an area inside the loops' box.
    double sum = 0;
    for (const auto& t : m.triangles) {
      const Eigen::Vector2d a = m.points[t[0]], b = m.points[t[1]], c = m.points[t[2]];
      const double twice = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
      EXPECT_GT(twice, 0) << "seed " << seed;
      sum += twice / 2;
    }
    EXPECT_GT(sum, 0) << "seed " << seed;
    EXPECT_LE(sum, box.volume() * (1 + 1e-9)) << "seed " << seed;
  }
  // Every kind of spoiling happened, and each ended in the outcome it should.
  EXPECT_GT(outcomes[Footprint::Crossing], 0);
  EXPECT_GT(outcomes[Footprint::Touching], 0);
  EXPECT_GT(outcomes[Footprint::NotFinite], 0);
  EXPECT_GT(outcomes[Footprint::Degenerate], 0);
  EXPECT_GT(outcomes[Footprint::Meshed], 0);  // duplicated and near-duplicated points, repaired
  EXPECT_EQ(outcomes[Footprint::Lost], 0);
}

// Repairs keep the area: duplicated and near-duplicated points, a spike out and back, and a
// zero-area loop beside the real one change nothing.
TEST(Triangulate2d, RepairsKeepTheArea) {
  const Loop square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const Loop repeated = {{0, 0}, {1, 0}, {1, 0}, {1, 1 - 1e-12}, {1, 1}, {0.5, 1}, {0.5, 1.5}, {0.5, 1}, {0, 1}, {0, 0}};
  const Loop flat = {{3, 3}, {4, 3}, {5, 3}};
  Mesh2d a, b;
  ASSERT_EQ(triangulate_loops_2d({square}, 0.2, a), Footprint::Meshed);
  ASSERT_EQ(triangulate_loops_2d({repeated, flat}, 0.2, b), Footprint::Meshed);
  expect_covers(a, 1, "square");
  expect_covers(b, 1, "repaired");
  // A square with a hole touching its border at a point is refused, not meshed.
  const Loop hole = {{0.5, 0}, {0.7, 0.4}, {0.3, 0.4}};
  EXPECT_EQ(triangulate_loops_2d({square, hole}, 0.2, a), Footprint::Touching);
  // Three points in a line but for rounding: a loop with no width, refused (CGAL's mesher
  // crashed on such a loop).
  const Loop line = {{405.72073057221525, -488.77057346745346},
                     {396.2240102886297, -453.84933423947842},
                     {400.97237043042151, -471.30995385346625}};
  EXPECT_NE(triangulate_loops_2d({line}, 3, a), Footprint::Meshed);
  // A bow tie crosses itself.
  EXPECT_EQ(triangulate_loops_2d({{{0, 0}, {2, 2}, {2, 0}, {0, 1}}}, 0.2, a), Footprint::Crossing);
}
