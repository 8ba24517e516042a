// Tests of the band-4 spherical-harmonic frames (src/frames/sh_frame.h): basis, conventions,
// exact rotations, projection onto the frame orbit and the frame fitting of Ray et al. 2016.
// All random data come from fixed-seed std::mt19937 generators.
#include "frames/sh_frame.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace {

using namespace mhx::frames;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;

Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    Vector3d v(g(rng), g(rng), g(rng));
    if (v.norm() > 1e-3) return v.normalized();
  }
}

Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

SH9 random_sh(std::mt19937& rng) {
  std::normal_distribution<double> g;
  SH9 a;
  for (int i = 0; i < 9; ++i) a[i] = g(rng);
  return a;
}

/// The 24 proper signed permutation matrices.
std::vector<Matrix3d> cube_symmetries() {
  std::vector<Matrix3d> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Matrix3d M = Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) M(r, p[r]) = (signs >> r) & 1 ? -1.0 : 1.0;
      if (M.determinant() > 0) out.push_back(M);
    }
  return out;
}

bool is_cube_symmetry(const Matrix3d& M, double tol) {
  for (int r = 0; r < 3; ++r) {
    int big = 0;
    for (int c = 0; c < 3; ++c) {
      const double v = std::abs(M(r, c));
      if (std::abs(v - 1) < tol) ++big;
      else if (v > tol) return false;
    }
    if (big != 1) return false;
  }
  return true;
}

/// True iff a lies on the frame orbit: it is the frame of its own recovered rotation.
bool is_valid_frame(const SH9& a, double tol) {
  return std::abs(a.norm() - 1) < tol && frame_distance(sh_from_rotation(rotation_from_sh(a)), a) < tol;
}

/// Gauss-Legendre nodes/weights on [-1, 1].
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0);
  w.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    x[i] = z;
    w[i] = 2 / ((1 - z * z) * dp * dp);
  }
}

/// Points and weights of a sphere quadrature exact for polynomials of degree <= 2*n-1 (n >= 5
/// covers products of two band-4 functions); weights sum to 4 pi.
void sphere_quadrature(int n, std::vector<Vector3d>& pts, std::vector<double>& wts) {
  std::vector<double> z, w;
  gauss_legendre(n, z, w);
  const int nphi = 2 * n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < nphi; ++j) {
      const double r = std::sqrt(1 - z[i] * z[i]), ph = 2 * kPi * j / nphi;
      pts.emplace_back(r * std::cos(ph), r * std::sin(ph), z[i]);
      wts.push_back(w[i] * 2 * kPi / nphi);
    }
}

Matrix3d axis_angle(const Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// Rotations that stress the Euler-angle extraction (beta = 0, pi and nearby) plus random ones.
std::vector<Matrix3d> test_rotations(std::mt19937& rng, int n_random) {
  std::vector<Matrix3d> Rs = cube_symmetries();
  Rs.push_back(axis_angle(Vector3d::UnitZ(), 0.3));
  Rs.push_back(axis_angle(Vector3d::UnitX(), 1e-9) * axis_angle(Vector3d::UnitZ(), 0.7));
  Rs.push_back(axis_angle(Vector3d::UnitY(), kPi - 1e-9) * axis_angle(Vector3d::UnitZ(), -1.1));
  Rs.push_back(axis_angle(Vector3d(1, 0, 0), kPi) * axis_angle(Vector3d::UnitZ(), 0.4));
  Rs.push_back(axis_angle(Vector3d(1, 2, 0), kPi));
  Rs.push_back(axis_angle(Vector3d(1, 1e-12, 1e-7), 2.0));
  for (int i = 0; i < n_random; ++i) Rs.push_back(random_rotation(rng));
  return Rs;
}

TEST(ShBasis, OrthonormalUnderSphereQuadrature) {
  std::vector<Vector3d> pts;
  std::vector<double> wts;
  sphere_quadrature(8, pts, wts);
  SHMatrix G = SHMatrix::Zero();
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const SH9 b = sh_basis(pts[k]);
    G += wts[k] * b * b.transpose();
  }
  EXPECT_LT((G - SHMatrix::Identity()).norm(), 1e-12);
}

TEST(ShBasis, PinnedOrderingAndSigns) {
  // Y_{4,0} at the pole; Y_{4,4} ~ cos(4 phi) and Y_{4,-4} ~ sin(4 phi) on the equator.
  const SH9 bz = sh_basis(Vector3d::UnitZ());
  EXPECT_NEAR(bz[4], 3.0 / (2.0 * std::sqrt(kPi)), 1e-14);
  for (int i = 0; i < 9; ++i) {
    if (i != 4) {
      EXPECT_NEAR(bz[i], 0.0, 1e-14);
    }
  }
  const double c44 = (3.0 / 16.0) * std::sqrt(35.0 / kPi);
  for (double phi : {0.1, 0.7, 2.0}) {
    const SH9 b = sh_basis(Vector3d(std::cos(phi), std::sin(phi), 0));
    EXPECT_NEAR(b[8], c44 * std::cos(4 * phi), 1e-13);
    EXPECT_NEAR(b[0], c44 * std::sin(4 * phi), 1e-13);
  }
  // Y_{4,1} ~ x z and Y_{4,-1} ~ y z, positive for x, y, z > 0 near the pole.
  const SH9 b = sh_basis(Vector3d(0.1, 0.2, 1).normalized());
  EXPECT_GT(b[5], 0);
  EXPECT_GT(b[3], 0);
}

TEST(ShReference, IsCubicQuarticUpToScaleAndConstant) {
  const SH9 ref = sh_reference_frame();
  EXPECT_NEAR(ref.norm(), 1.0, 1e-15);
  EXPECT_NEAR(ref[4], std::sqrt(7.0 / 12.0), 1e-15);
  EXPECT_NEAR(ref[8], std::sqrt(5.0 / 12.0), 1e-15);
  auto quartic = [](const Vector3d& d) { return std::pow(d.x(), 4) + std::pow(d.y(), 4) + std::pow(d.z(), 4); };
  const Vector3d p = Vector3d(1, 0, 0), q = Vector3d(1, 1, 1).normalized();
  const double c = (sh_eval(ref, p) - sh_eval(ref, q)) / (quartic(p) - quartic(q));
  const double d = sh_eval(ref, p) - c * quartic(p);
  EXPECT_NEAR(c, 3.75 * std::sqrt(7.0 / (12.0 * kPi)), 1e-13);
  EXPECT_NEAR(d, -0.6 * c, 1e-13);
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const Vector3d u = random_unit(rng);
    EXPECT_NEAR(sh_eval(ref, u), c * quartic(u) + d, 1e-12);
  }
}

TEST(ShRotation, ZRotationMatchesEvaluation) {
  std::mt19937 rng(2);
  for (int i = 0; i < 20; ++i) {
    const SH9 a = random_sh(rng);
    const double th = std::uniform_real_distribution<double>(-4, 4)(rng);
    const SH9 b = sh_rotation_z(th) * a;
    const Matrix3d R = axis_angle(Vector3d::UnitZ(), th);
    for (int k = 0; k < 10; ++k) {
      const Vector3d u = random_unit(rng);
      EXPECT_NEAR(sh_eval(b, u), sh_eval(a, R.transpose() * u), 1e-12);
    }
  }
}

TEST(ShRotation, MatchesEvaluationAtRotatedDirection) {
  std::mt19937 rng(3);
  for (const Matrix3d& R : test_rotations(rng, 100)) {
    const SH9 a = random_sh(rng);
    const SH9 b = sh_rotation(R) * a;
    EXPECT_LT((sh_rotate(R, a) - b).norm(), 1e-13);
    for (int k = 0; k < 8; ++k) {
      const Vector3d u = random_unit(rng);
      EXPECT_NEAR(sh_eval(b, u), sh_eval(a, R.transpose() * u), 1e-12 * (1 + a.norm()));
    }
  }
}

TEST(ShRotation, CubeSymmetriesFixTheReference) {
  const std::vector<Matrix3d> syms = cube_symmetries();
  ASSERT_EQ(syms.size(), 24u);
  const SH9 ref = sh_reference_frame();
  for (const Matrix3d& S : syms) EXPECT_LT(frame_distance(sh_from_rotation(S), ref), 1e-14);
  // A rotation that is not a cube symmetry moves it.
  EXPECT_GT(frame_distance(sh_from_rotation(axis_angle(Vector3d::UnitZ(), kPi / 4)), ref), 0.5);
  EXPECT_GT(frame_distance(sh_from_rotation(axis_angle(Vector3d(1, 1, 1), kPi / 3)), ref), 0.5);
}

TEST(ShRotation, OrthogonalAndComposes) {
  std::mt19937 rng(4);
  const std::vector<Matrix3d> Rs = test_rotations(rng, 40);
  for (std::size_t i = 0; i < Rs.size(); ++i) {
    const SHMatrix M = sh_rotation(Rs[i]);
    EXPECT_LT((M.transpose() * M - SHMatrix::Identity()).norm(), 1e-13);
    EXPECT_NEAR(M.determinant(), 1.0, 1e-12);
    const Matrix3d& R2 = Rs[(i * 7 + 3) % Rs.size()];
    EXPECT_LT((sh_rotation(Rs[i] * R2) - M * sh_rotation(R2)).norm(), 1e-12);
    EXPECT_LT((sh_rotation(Rs[i].transpose()) - M.transpose()).norm(), 1e-12);
  }
  EXPECT_LT((sh_rotation(Matrix3d::Identity()) - SHMatrix::Identity()).norm(), 1e-15);
}

TEST(ShFrame, AxesAreTheColumnsOfTheRotation) {
  std::mt19937 rng(5);
  const SH9 ref = sh_reference_frame();
  const double top = sh_eval(ref, Vector3d::UnitX());
  for (int i = 0; i < 30; ++i) {
    const Matrix3d R = random_rotation(rng);
    const SH9 f = sh_from_rotation(R);
    EXPECT_NEAR(f.norm(), 1.0, 1e-13);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(sh_eval(f, R.col(c)), top, 1e-12);
      EXPECT_NEAR(sh_eval(f, -R.col(c)), top, 1e-12);
    }
    for (int k = 0; k < 20; ++k) EXPECT_LT(sh_eval(f, random_unit(rng)), top + 1e-12);
  }
}

TEST(ShFrame, DistanceIsInvariantUnderCommonRotation) {
  std::mt19937 rng(6);
  for (int i = 0; i < 30; ++i) {
    const SH9 a = sh_from_rotation(random_rotation(rng)), b = sh_from_rotation(random_rotation(rng));
    const Matrix3d Q = random_rotation(rng);
    EXPECT_NEAR(frame_distance(sh_rotate(Q, a), sh_rotate(Q, b)), frame_distance(a, b), 1e-13);
    EXPECT_NEAR(frame_distance(a, b), (a - b).norm(), 0.0);
  }
}

TEST(ShProjection, ExactFramesAreFixed) {
  std::mt19937 rng(7);
  for (const Matrix3d& R : test_rotations(rng, 50)) {
    const SH9 f = sh_from_rotation(R);
    EXPECT_LT(frame_distance(project_to_frame(f), f), 1e-12);
    EXPECT_LT(frame_distance(project_to_frame(3.5 * f), f), 1e-12);
  }
}

TEST(ShProjection, RecoversNoisyFrames) {
  std::mt19937 rng(8);
  for (double noise : {1e-3, 0.05, 0.2}) {
    for (int i = 0; i < 100; ++i) {
      const SH9 f = sh_from_rotation(random_rotation(rng));
      const SH9 e = noise * random_sh(rng).normalized();
      const SH9 p = project_to_frame(f + e);
      EXPECT_LT(frame_distance(p, f), noise) << "noise " << noise << " sample " << i;
      EXPECT_TRUE(is_valid_frame(p, 1e-12));
    }
  }
}

TEST(ShProjection, AtLeastAsGoodAsBruteForceOnArbitraryVectors) {
  std::mt19937 rng(9);
  std::vector<SH9> samples;
  for (int i = 0; i < 20000; ++i) samples.push_back(sh_from_rotation(random_rotation(rng)));
  // Random vectors, frames plus large noise, and sums of two frames (averages in fitting), the
  // hardest case: their objective has several local maxima of nearly equal value.
  for (int i = 0; i < 900; ++i) {
    SH9 a = random_sh(rng);
    if (i % 3 == 1) a += sh_from_rotation(random_rotation(rng));
    if (i % 3 == 2) a = sh_from_rotation(random_rotation(rng)) + sh_from_rotation(random_rotation(rng));
    const SH9 p = project_to_frame(a);
    EXPECT_TRUE(is_valid_frame(p, 1e-12));
    double best = -1e9;
    for (const SH9& s : samples) best = std::max(best, a.dot(s));
    EXPECT_GE(a.dot(p), best - 1e-12) << "sample " << i;
  }
}

TEST(ShProjection, EquivariantUnderRotation) {
  std::mt19937 rng(10);
  for (int i = 0; i < 40; ++i) {
    const SH9 a = random_sh(rng);
    const Matrix3d Q = random_rotation(rng);
    EXPECT_LT(frame_distance(project_to_frame(sh_rotate(Q, a)), sh_rotate(Q, project_to_frame(a))), 1e-9);
  }
}

TEST(ShProjection, ZeroVectorGivesReference) {
  EXPECT_LT(frame_distance(project_to_frame(SH9::Zero()), sh_reference_frame()), 0.0 + 1e-15);
  EXPECT_TRUE(rotation_from_sh(SH9::Zero()).isIdentity());
  EXPECT_LT(frame_distance(average_frames({}), sh_reference_frame()), 1e-15);
}

TEST(ShProjection, RotationFromShRoundTripsUpToCubeSymmetry) {
  std::mt19937 rng(11);
  for (const Matrix3d& R : test_rotations(rng, 100)) {
    const Matrix3d R2 = rotation_from_sh(sh_from_rotation(R));
    EXPECT_NEAR(R2.determinant(), 1.0, 1e-12);
    EXPECT_LT((R2.transpose() * R2 - Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_TRUE(is_cube_symmetry(R.transpose() * R2, 1e-9)) << R.transpose() * R2;
  }
}

TEST(ShNearestWithAxis, HasTheAxisAndBeatsBruteForce) {
  std::mt19937 rng(12);
  for (int i = 0; i < 40; ++i) {
    const SH9 a = i % 2 ? random_sh(rng) : SH9(sh_from_rotation(random_rotation(rng)) + 0.3 * random_sh(rng));
    Vector3d n = random_unit(rng);
    if (i == 0) n = Vector3d::UnitZ();
    if (i == 2) n = -Vector3d::UnitZ();
    if (i == 4) n = Vector3d::UnitX();
    const SH9 f = nearest_frame_with_axis(a, n);
    EXPECT_TRUE(is_valid_frame(f, 1e-12));
    const Matrix3d R = rotation_from_sh(f);
    const double best_col = (R.transpose() * n).cwiseAbs().maxCoeff();
    EXPECT_GT(best_col, 1 - 1e-10);
    // Brute force over the rotation about n, built independently from an orthonormal basis.
    const Vector3d u = n.unitOrthogonal(), v = n.cross(u);
    double brute = 1e9;
    for (int k = 0; k < 2000; ++k) {
      const double th = (kPi / 2) * k / 2000;
      Matrix3d B;
      B.col(0) = std::cos(th) * u + std::sin(th) * v;
      B.col(1) = -std::sin(th) * u + std::cos(th) * v;
      B.col(2) = n;
      brute = std::min(brute, frame_distance(a, sh_from_rotation(B)));
    }
    EXPECT_LE(frame_distance(a, f), brute + 1e-12);
    EXPECT_GT(frame_distance(a, f), brute - 1e-4);  // the brute force is fine enough to be close
  }
  // A frame that already has the axis is returned unchanged.
  const Matrix3d R = random_rotation(rng);
  const SH9 g = sh_from_rotation(R);
  for (int c = 0; c < 3; ++c) EXPECT_LT(frame_distance(nearest_frame_with_axis(g, R.col(c)), g), 1e-12);
}

TEST(ShFit, ThreeOrthogonalVectorsGiveTheirFrame) {
  std::mt19937 rng(13);
  for (int i = 0; i < 20; ++i) {
    const Matrix3d R = random_rotation(rng);
    const std::vector<Vector3d> t = {2.0 * R.col(0), -0.5 * R.col(1), 3.0 * R.col(2)};
    EXPECT_LT(frame_distance(fit_frame_to_vectors(t), sh_from_rotation(R)), 1e-12);
  }
}

TEST(ShFit, OppositePairPlusOrthogonalGivesOrthogonalFrame) {
  // Ray et al. Fig. 4b: two opposite vectors and one orthogonal one.
  const std::vector<Vector3d> t = {Vector3d::UnitX(), -Vector3d::UnitX(), Vector3d::UnitY()};
  EXPECT_LT(frame_distance(fit_frame_to_vectors(t), sh_reference_frame()), 1e-12);
  std::mt19937 rng(14);
  const Matrix3d R = random_rotation(rng);
  const std::vector<Vector3d> tr = {R.col(2), -R.col(2), 0.7 * R.col(0)};
  EXPECT_LT(frame_distance(fit_frame_to_vectors(tr), sh_from_rotation(R)), 1e-12);
}

TEST(ShFit, GeneralTripleGivesValidFrameIndependentOfOrder) {
  const std::vector<Vector3d> t = {Vector3d(1, 0, 0), Vector3d(0.3, 1, 0), Vector3d(0.2, -0.4, 1)};
  const SH9 f = fit_frame_to_vectors(t);
  EXPECT_TRUE(is_valid_frame(f, 1e-12));
  const std::vector<Vector3d> t2 = {t[2], t[0], t[1]};
  EXPECT_LT(frame_distance(fit_frame_to_vectors(t2), f), 1e-9);
  // The fitted frame is not one of the trivial answers.
  EXPECT_GT(frame_distance(f, sh_reference_frame()), 1e-3);
}

TEST(ShFit, EquivariantUnderCommonRotation) {
  std::mt19937 rng(15);
  for (int i = 0; i < 20; ++i) {
    std::vector<Vector3d> t;
    const int n = 3 + i % 4;
    for (int k = 0; k < n; ++k) t.push_back(random_unit(rng));
    const Matrix3d Q = random_rotation(rng);
    std::vector<Vector3d> tq;
    for (const Vector3d& v : t) tq.push_back(Q * v);
    const SH9 f = fit_frame_to_vectors(t);
    EXPECT_TRUE(is_valid_frame(f, 1e-12));
    EXPECT_LT(frame_distance(fit_frame_to_vectors(tq), sh_rotate(Q, f)), 1e-9);
  }
}

TEST(ShFit, PerVectorFrameHasAnAxisAlongTheVector) {
  std::mt19937 rng(16);
  for (int i = 0; i < 20; ++i) {
    const Vector3d ti = random_unit(rng);
    std::vector<Vector3d> others;
    for (int k = 0; k < 1 + i % 4; ++k) others.push_back(random_unit(rng));
    others.push_back(-2.0 * ti);  // collinear, ignored
    const SH9 a = fit_frame_per_vector(ti, others);
    EXPECT_TRUE(is_valid_frame(a, 1e-12));
    EXPECT_GT((rotation_from_sh(a).transpose() * ti).cwiseAbs().maxCoeff(), 1 - 1e-9);
  }
  // One partner: exactly the frame {ti, ti x tj, ...}.
  const SH9 a = fit_frame_per_vector(Vector3d::UnitX(), {Vector3d(1, 1, 0)});
  EXPECT_LT(frame_distance(a, sh_reference_frame()), 1e-12);
  // The per-vector step and average_frames compose to fit_frame_to_vectors.
  const std::vector<Vector3d> t = {Vector3d(1, 0, 0), Vector3d(0.3, 1, 0), Vector3d(0.2, -0.4, 1)};
  std::vector<SH9> ai;
  for (std::size_t i = 0; i < t.size(); ++i) {
    std::vector<Vector3d> o;
    for (std::size_t j = 0; j < t.size(); ++j)
      if (j != i) o.push_back(t[j]);
    ai.push_back(fit_frame_per_vector(t[i], o));
  }
  EXPECT_LT(frame_distance(average_frames(ai), fit_frame_to_vectors(t)), 1e-12);
}

TEST(ShFit, CollinearInputsGiveAFrameAlongThem) {
  std::mt19937 rng(17);
  for (int i = 0; i < 10; ++i) {
    const Vector3d n = random_unit(rng);
    const std::vector<Vector3d> t = {n, -3.0 * n, 0.5 * n};
    const SH9 f = fit_frame_to_vectors(t);
    EXPECT_TRUE(is_valid_frame(f, 1e-12));
    EXPECT_GT((rotation_from_sh(f).transpose() * n).cwiseAbs().maxCoeff(), 1 - 1e-9);
    EXPECT_LT(frame_distance(f, fit_frame_to_vectors(t)), 0.0 + 1e-300);  // deterministic
    EXPECT_LT(frame_distance(fit_frame_to_vectors({n}), f), 1e-12);
    EXPECT_LT(frame_distance(frame_with_axis(-n), frame_with_axis(n)), 1e-12);
  }
  EXPECT_LT(frame_distance(fit_frame_to_vectors({}), sh_reference_frame()), 1e-15);
  EXPECT_LT(frame_distance(fit_frame_to_vectors({Vector3d::Zero()}), sh_reference_frame()), 1e-15);
  EXPECT_LT(frame_distance(fit_frame_to_vectors({Vector3d::UnitZ()}), sh_reference_frame()), 1e-15);
}

}  // namespace
