// Hex quality measures on hand-made hexes: the scaled Jacobian's known values and invariances,
// exact trilinear volumes, the conformity check, and quality-guarded smoothing.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "hexmesh/hex_mesh.h"
#include "hexmesh/smooth.h"

using namespace mhx;
using hexmesh::Vec3;

namespace {

std::array<Vec3, 8> unit_cube() {
  return {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0),
          Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 1, 1), Vec3(0, 1, 1)};
}

std::array<Vec3, 8> transformed(std::array<Vec3, 8> x, const Eigen::Matrix3d& m, const Vec3& t) {
  for (auto& p : x) p = m * p + t;
  return x;
}

}  // namespace

TEST(ScaledJacobian, CubeIsOneWhateverItsPlaceSizeAndRotation) {
  EXPECT_NEAR(hexmesh::scaled_jacobian(unit_cube()), 1.0, 1e-12);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(hexmesh::scaled_jacobian(transformed(unit_cube(), 3.5 * r, Vec3(4, -2, 9))), 1.0, 1e-12);
  // A box of any proportions has unit scaled Jacobian too.
  EXPECT_NEAR(hexmesh::scaled_jacobian(transformed(unit_cube(), Vec3(5, 0.1, 2).asDiagonal(), Vec3::Zero())), 1.0,
              1e-12);
}

TEST(ScaledJacobian, ShearGivesTheSineOfTheAngle) {
  // A parallelepiped sheared by angle a in the x–z plane: every corner sees the same unit
  // vectors up to sign, with determinant cos(a).
  const double a = 0.6;
  Eigen::Matrix3d shear = Eigen::Matrix3d::Identity();
  shear(0, 2) = std::tan(a);
  EXPECT_NEAR(hexmesh::scaled_jacobian(transformed(unit_cube(), shear, Vec3::Zero())), std::cos(a), 1e-12);
}

TEST(ScaledJacobian, InvertedAndMirroredHexesAreNotPositive) {
  auto x = unit_cube();
  std::swap(x[0], x[4]), std::swap(x[1], x[5]), std::swap(x[2], x[6]), std::swap(x[3], x[7]);  // mirrored
  EXPECT_LT(hexmesh::scaled_jacobian(x), 0);
  auto y = unit_cube();
  y[6] = Vec3(-0.5, -0.5, -0.5);  // a corner pulled through the opposite one
  EXPECT_LE(hexmesh::scaled_jacobian(y), 0);
  auto z = unit_cube();
  z[1] = z[0];  // a collapsed edge
  EXPECT_EQ(hexmesh::scaled_jacobian(z), 0);
}

TEST(HexVolume, ExactForAffineAndTrilinearHexes) {
  const Eigen::Matrix3d m = (Eigen::Matrix3d() << 2, 0.3, 0.1, 0, 1.5, 0.2, 0.4, 0, 0.8).finished();
  EXPECT_NEAR(hexmesh::hex_volume(transformed(unit_cube(), m, Vec3(1, 2, 3))), m.determinant(), 1e-12);
  // A frustum-like hex: top face scaled by 1/2 about its centre. Trilinear volume
  // ∫ s(w)² dw with s = 1 − w/2 is 7/12.
  auto x = unit_cube();
  for (int i = 4; i < 8; ++i) x[i] = Vec3(0.25 + 0.5 * x[i].x(), 0.25 + 0.5 * x[i].y(), 1);
  EXPECT_NEAR(hexmesh::hex_volume(x), 7.0 / 12.0, 1e-12);
}

TEST(MeshQuality, SharedFaceIsConformalAShiftedOneIsNot) {
  // Two unit cubes side by side sharing the face x = 1.
  hexmesh::HexMesh m;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) m.nodes.emplace_back(i, j, k);
  auto id = [](int i, int j, int k) { return (k * 2 + j) * 3 + i; };
  for (int c = 0; c < 2; ++c)
    m.hexes.push_back({id(c, 0, 0), id(c + 1, 0, 0), id(c + 1, 1, 0), id(c, 1, 0), id(c, 0, 1), id(c + 1, 0, 1),
                       id(c + 1, 1, 1), id(c, 1, 1)});
  m.block = {BlockId(0), BlockId(1)};
  // The solid is the box [0,2]×[0,1]×[0,1].
  auto dist = [](const Vec3& p) {
    return std::min({p.x(), 2 - p.x(), p.y(), 1 - p.y(), p.z(), 1 - p.z()});
  };
  auto q = hexmesh::assess_quality(m, dist, 1e-6);
  EXPECT_EQ(q.nonconformal_faces, 0);
  EXPECT_EQ(q.boundary_quads, 10);
  EXPECT_NEAR(q.boundary_area, 10.0, 1e-12);
  EXPECT_NEAR(q.volume, 2.0, 1e-12);
  EXPECT_NEAR(q.min_scaled_jacobian, 1.0, 1e-12);
  EXPECT_EQ(q.inverted, 0);
  // Give the second hex its own copies of the shared nodes: the two faces no longer match.
  for (int j = 0; j < 2; ++j)
    for (int k = 0; k < 2; ++k) m.nodes.emplace_back(1, j, k);
  const int base = 12;
  m.hexes[1][0] = base + 0, m.hexes[1][3] = base + 2, m.hexes[1][4] = base + 1, m.hexes[1][7] = base + 3;
  q = hexmesh::assess_quality(m, dist, 1e-6);
  EXPECT_EQ(q.nonconformal_faces, 2);
}

namespace {

/// An n×n×n grid of unit hexes, node (i, j, k) at index (k (n+1) + j)(n+1) + i.
hexmesh::HexMesh grid(int n) {
  hexmesh::HexMesh m;
  auto id = [n](int i, int j, int k) { return (k * (n + 1) + j) * (n + 1) + i; };
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) m.nodes.emplace_back(i, j, k);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        m.hexes.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k), id(i, j, k + 1),
                           id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
        m.block.push_back(BlockId(0));
      }
  return m;
}

}  // namespace

// Smoothing a 3×3×3 grid whose interior nodes were pushed aside, and whose bottom-face nodes
// were slid along that face: the interior nodes come back towards the regular grid, the face's
// nodes stay on it (z = 0), the fixed ones do not move, the worst hex gets no worse and the
// mean scaled Jacobian rises.
TEST(Smoothing, RestoresADisturbedGridKeepingConstraints) {
  const int n = 3;
  hexmesh::HexMesh m = grid(n);
  hexmesh::NodeFreedom freedom;
  freedom.kind.assign(m.nodes.size(), hexmesh::NodeFreedom::kFixed);
  for (size_t v = 0; v < m.nodes.size(); ++v) {
    const Vec3& p = m.nodes[v];
    const bool inside = p.minCoeff() > 0 && p.maxCoeff() < n;
    const bool bottom = p.z() == 0 && p.x() > 0 && p.x() < n && p.y() > 0 && p.y() < n;
    if (inside) freedom.kind[v] = hexmesh::NodeFreedom::kFree, m.nodes[v] += Vec3(0.3, -0.2, 0.25);
    if (bottom) freedom.kind[v] = 0, m.nodes[v] += Vec3(0.3, 0.2, 0);
  }
  freedom.project = [](int surface, const Vec3& p) -> std::optional<Vec3> {
    EXPECT_EQ(surface, 0);
    return Vec3(p.x(), p.y(), 0);
  };
  const hexmesh::HexMesh before = m;
  const auto st = hexmesh::smooth_mesh(m, freedom);
  EXPECT_GT(st.moves, 0);
  EXPECT_GE(st.min_after, st.min_before);
  EXPECT_GT(st.avg_after, st.avg_before + 0.02);
  double worst_before = 1, worst_after = 1;
  for (size_t h = 0; h < m.hexes.size(); ++h) {
    std::array<Vec3, 8> a, b;
    for (int k = 0; k < 8; ++k) a[k] = before.nodes[m.hexes[h][k]], b[k] = m.nodes[m.hexes[h][k]];
    worst_before = std::min(worst_before, hexmesh::scaled_jacobian(a));
    worst_after = std::min(worst_after, hexmesh::scaled_jacobian(b));
  }
  EXPECT_NEAR(worst_after, st.min_after, 1e-12);
  EXPECT_GE(worst_after, worst_before);
  for (size_t v = 0; v < m.nodes.size(); ++v) {
    if (freedom.kind[v] == hexmesh::NodeFreedom::kFixed) {
      EXPECT_EQ(m.nodes[v], before.nodes[v]) << v;
    }
    if (freedom.kind[v] == 0) {
      EXPECT_EQ(m.nodes[v].z(), 0.0) << v;
    }
  }
  // The interior nodes are nearer the regular grid than they were pushed.
  const hexmesh::HexMesh regular = grid(n);
  for (size_t v = 0; v < m.nodes.size(); ++v)
    if (freedom.kind[v] == hexmesh::NodeFreedom::kFree) {
      EXPECT_LT((m.nodes[v] - regular.nodes[v]).norm(), (before.nodes[v] - regular.nodes[v]).norm()) << v;
    }
}
