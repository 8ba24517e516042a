// Band-4 spherical-harmonic cube frames: basis, exact rotations (ZYZ Euler angles through the
// closed-form z rotation and the fixed Rx(pi/2) matrix), projection onto the frame orbit and the
// frame fitting of Ray et al. 2016 ("Practical 3D frame field generation", eqs. 1 and 2).
// Representation after Huang et al. 2011; see sh_frame.h for the pinned conventions.
#include "frames/sh_frame.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace mhx::frames {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;
const double kRef4 = std::sqrt(7.0 / 12.0);
const double kRef8 = std::sqrt(5.0 / 12.0);

/// \brief Rotation about +z of the coefficients, in place (closed form).
void rotate_z_inplace(double theta, SH9& c) {
  for (int m = 1; m <= 4; ++m) {
    const double cs = std::cos(m * theta), sn = std::sin(m * theta);
    const double cc = c[4 + m], ss = c[4 - m];  // cos(m phi) and sin(m phi) parts
    c[4 + m] = cs * cc - sn * ss;
    c[4 - m] = sn * cc + cs * ss;
  }
}

/// \brief The fixed 9x9 matrix of the rotation by +pi/2 about +x.
SHMatrix make_rot_x_half_pi() {
  const double s2 = std::sqrt(2.0) / 4, s5 = std::sqrt(5.0) / 4, s7 = std::sqrt(7.0) / 4;
  const double s14 = std::sqrt(14.0) / 4, s35 = std::sqrt(35.0) / 8;
  SHMatrix X = SHMatrix::Zero();
  X(0, 5) = s14;   X(0, 7) = -s2;
  X(1, 1) = -0.75; X(1, 3) = s7;
  X(2, 5) = s2;    X(2, 7) = s14;
  X(3, 1) = s7;    X(3, 3) = 0.75;
  X(4, 4) = 0.375; X(4, 6) = s5;   X(4, 8) = s35;
  X(5, 0) = -s14;  X(5, 2) = -s2;
  X(6, 4) = s5;    X(6, 6) = 0.5;  X(6, 8) = -s7;
  X(7, 0) = s2;    X(7, 2) = -s14;
  X(8, 4) = s35;   X(8, 6) = -s7;  X(8, 8) = 0.125;
  return X;
}

/// \brief ZYZ Euler angles with R = Rz(alpha) Ry(beta) Rz(gamma), accurate also near beta = 0, pi.
struct Zyz {
  double alpha, beta, gamma;
};

double wrap_angle(double a) { return std::remainder(a, 2 * kPi); }

Zyz zyz_angles(const Matrix3d& R) {
  const double sb = std::hypot(R(0, 2), R(1, 2));
  Zyz e{std::atan2(R(1, 2), R(0, 2)), std::atan2(sb, R(2, 2)), std::atan2(R(2, 1), -R(2, 0))};
  // alpha and gamma come from entries of size sin(beta); near beta = 0 (resp. pi) only their sum
  // (resp. difference) matters and is read accurately from the large entries, so correct it.
  if (R(2, 2) >= 0) {
    const double sum = std::atan2(R(1, 0) - R(0, 1), R(0, 0) + R(1, 1));
    const double d = wrap_angle(sum - (e.alpha + e.gamma));
    e.alpha += d / 2;
    e.gamma += d / 2;
  } else {
    const double diff = std::atan2(-(R(1, 0) + R(0, 1)), R(1, 1) - R(0, 0));
    const double d = wrap_angle(diff - (e.alpha - e.gamma));
    e.alpha += d / 2;
    e.gamma -= d / 2;
  }
  return e;
}

/// \brief Precomputed tables: the Rx(pi/2) matrix and the so(3) generators.
struct Tables {
  SHMatrix X;                 // sh rotation of Rx(pi/2)
  std::array<SHMatrix, 3> L;  // d/dt sh_rotation(exp(t [e_k]x)) at t = 0
};

const Tables& tables() {
  static const Tables t = [] {
    Tables r;
    r.X = make_rot_x_half_pi();
    SHMatrix Lz = SHMatrix::Zero();
    for (int m = 1; m <= 4; ++m) {
      Lz(4 + m, 4 - m) = -m;
      Lz(4 - m, 4 + m) = m;
    }
    // Generator about axis Q e_z is rho(Q) Lz rho(Q)^T; Ry(pi/2) e_z = e_x, Rx(-pi/2) e_z = e_y.
    const SHMatrix Ry90 = r.X.transpose() * sh_rotation_z(kPi / 2) * r.X;
    r.L[0] = Ry90 * Lz * Ry90.transpose();
    r.L[1] = r.X.transpose() * Lz * r.X;
    r.L[2] = Lz;
    return r;
  }();
  return t;
}

/// \brief A rotation Q with Q e_z = +-n, chosen deterministically: the minimal rotation from e_z
/// to whichever of +-n has z >= 0 (Rodrigues' formula, never singular there).
Matrix3d rotation_taking_z_to(Vector3d n) {
  n.normalize();
  if (n.z() < 0) n = -n;
  const Vector3d v(-n.y(), n.x(), 0.0);  // e_z x n
  Matrix3d K;
  K << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return Matrix3d::Identity() + K + K * K / (1.0 + n.z());
}

/// \brief Seeding grid for the projection: Fibonacci directions n on the upper hemisphere with
/// Q_n e_z = n, and the rows rho(Q_n) e_4, rho(Q_n) e_0, rho(Q_n) e_8, so that M a gives the
/// coefficients 4, 0, 8 of a seen from n (see nearest_frame_with_axis).
struct AxisGrid {
  std::vector<Matrix3d> Q;
  Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor> M;
};

const AxisGrid& axis_grid() {
  static const AxisGrid g = [] {
    constexpr int kDirs = 150;
    const double golden = kPi * (3.0 - std::sqrt(5.0));
    AxisGrid r;
    r.M.resize(3 * kDirs, 9);
    for (int i = 0; i < kDirs; ++i) {
      const double z = (i + 0.5) / kDirs, rho = std::sqrt(1 - z * z), phi = golden * i;
      r.Q.push_back(rotation_taking_z_to(Vector3d(rho * std::cos(phi), rho * std::sin(phi), z)));
      const SHMatrix S = sh_rotation(r.Q.back());
      r.M.row(3 * i) = S.col(4).transpose();
      r.M.row(3 * i + 1) = S.col(0).transpose();
      r.M.row(3 * i + 2) = S.col(8).transpose();
    }
    return r;
  }();
  return g;
}

Matrix3d exp_so3(const Vector3d& w) {
  const double th = w.norm();
  if (th == 0.0) return Matrix3d::Identity();
  return Eigen::AngleAxisd(th, w / th).toRotationMatrix();
}

Matrix3d reorthonormalize(const Matrix3d& R) {
  return Eigen::Quaterniond(R).normalized().toRotationMatrix();
}

/// \brief Newton ascent of <a, sh_from_rotation(R)> over R (left perturbations exp(w) R), with a
/// gradient fallback where the Hessian is not negative definite, a step cap and backtracking.
double ascend(const SH9& a, Matrix3d& R) {
  const Tables& t = tables();
  SH9 s = sh_from_rotation(R);
  double f = a.dot(s);
  for (int it = 0; it < 100; ++it) {
    std::array<SH9, 3> u;
    Vector3d g;
    for (int k = 0; k < 3; ++k) {
      u[k] = t.L[k] * s;
      g[k] = a.dot(u[k]);
    }
    if (g.norm() < 1e-15) break;
    Matrix3d H;
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) H(k, l) = a.dot(t.L[k] * u[l]);
    H = 0.5 * (H + H.transpose()).eval();
    Vector3d step = g * (3.0 / 20.0);  // 20/3 = |L_k s|^2: exact Newton step at a = s
    Eigen::LLT<Matrix3d> llt(-H);
    if (llt.info() == Eigen::Success) step = llt.solve(g);
    if (step.norm() > 0.5) step *= 0.5 / step.norm();
    bool accepted = false;
    for (int ls = 0; ls < 40 && !accepted; ++ls) {
      const Matrix3d Rn = reorthonormalize(exp_so3(step) * R);
      const SH9 sn = sh_from_rotation(Rn);
      const double fn = a.dot(sn);
      if (fn >= f - 1e-15) {
        R = Rn;
        s = sn;
        f = fn;
        accepted = true;
      } else {
        step *= 0.5;
      }
    }
    if (!accepted || step.norm() < 1e-11) break;
  }
  return f;
}

/// \brief out = v / |v| and true, or false if v is zero or not finite.
bool normalize_nonzero(const Vector3d& v, Vector3d& out) {
  const double n = v.stableNorm();
  if (!(n > 0.0) || !std::isfinite(n)) return false;
  out = v / n;
  return true;
}

/// \brief Eq. (1) on unit vectors: skips index `skip`; returns false if no non-collinear partner.
bool fit_unit(const Vector3d& e1, const std::vector<Vector3d>& units, std::size_t skip,
              double collinear_sin, SH9& out) {
  SH9 sum = SH9::Zero();
  int count = 0;
  for (std::size_t j = 0; j < units.size(); ++j) {
    if (j == skip) continue;
    const Vector3d c = e1.cross(units[j]);
    const double cn = c.norm();
    if (!(cn > collinear_sin)) continue;
    const Vector3d e3 = c / cn;
    const Vector3d e2 = e3.cross(e1);
    Matrix3d R;
    R.col(0) = e1;
    R.col(1) = e2;
    R.col(2) = e3;
    sum += sh_from_rotation(R);
    ++count;
  }
  if (count == 0) return false;
  out = project_to_frame(sum);
  return true;
}

}  // namespace

SH9 sh_reference_frame() {
  SH9 a = SH9::Zero();
  a[4] = kRef4;
  a[8] = kRef8;
  return a;
}

SH9 sh_basis(const Vector3d& d) {
  const double x = d.x(), y = d.y(), z = d.z();
  const double x2 = x * x, y2 = y * y, z2 = z * z;
  const double ip = 1.0 / kPi;
  SH9 b;
  b[0] = 0.75 * std::sqrt(35 * ip) * x * y * (x2 - y2);
  b[1] = 0.75 * std::sqrt(17.5 * ip) * y * z * (3 * x2 - y2);
  b[2] = 0.75 * std::sqrt(5 * ip) * x * y * (7 * z2 - 1);
  b[3] = 0.75 * std::sqrt(2.5 * ip) * y * z * (7 * z2 - 3);
  b[4] = 0.1875 * std::sqrt(ip) * (35 * z2 * z2 - 30 * z2 + 3);
  b[5] = 0.75 * std::sqrt(2.5 * ip) * x * z * (7 * z2 - 3);
  b[6] = 0.375 * std::sqrt(5 * ip) * (x2 - y2) * (7 * z2 - 1);
  b[7] = 0.75 * std::sqrt(17.5 * ip) * x * z * (x2 - 3 * y2);
  b[8] = 0.1875 * std::sqrt(35 * ip) * (x2 * x2 - 6 * x2 * y2 + y2 * y2);
  return b;
}

double sh_eval(const SH9& a, const Vector3d& unit_dir) { return a.dot(sh_basis(unit_dir)); }

SHMatrix sh_rotation_z(double theta) {
  SHMatrix M = SHMatrix::Zero();
  M(4, 4) = 1.0;
  for (int m = 1; m <= 4; ++m) {
    const double cs = std::cos(m * theta), sn = std::sin(m * theta);
    M(4 + m, 4 + m) = cs;
    M(4 + m, 4 - m) = -sn;
    M(4 - m, 4 + m) = sn;
    M(4 - m, 4 - m) = cs;
  }
  return M;
}

SHMatrix sh_rotation(const Matrix3d& R) {
  // Ry(beta) = Rx(-pi/2) Rz(beta) Rx(pi/2), so rho(R) = Rz(a) X^T Rz(b) X Rz(g).
  const Zyz e = zyz_angles(R);
  const SHMatrix& X = tables().X;
  return sh_rotation_z(e.alpha) * X.transpose() * sh_rotation_z(e.beta) * X * sh_rotation_z(e.gamma);
}

SH9 sh_rotate(const Matrix3d& R, const SH9& a) {
  const Zyz e = zyz_angles(R);
  const SHMatrix& X = tables().X;
  SH9 v = a;
  rotate_z_inplace(e.gamma, v);
  v = X * v;
  rotate_z_inplace(e.beta, v);
  v = X.transpose() * v;
  rotate_z_inplace(e.alpha, v);
  return v;
}

SH9 sh_from_rotation(const Matrix3d& R) { return sh_rotate(R, sh_reference_frame()); }

Matrix3d rotation_from_sh(const SH9& a) {
  const double n = a.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return Matrix3d::Identity();
  const SH9 an = a / n;
  // <a, frame(R)> is proportional to a(r1) + a(r2) + a(r3) over the axes r_k of R. Screen every
  // grid direction by the exact best score of the frames having that axis (closed form, as in
  // nearest_frame_with_axis), then run Newton ascents from the best few distinct such frames.
  const AxisGrid& grid = axis_grid();
  const Eigen::VectorXd b = grid.M * an;
  const std::size_t nd = grid.Q.size();
  std::vector<std::pair<double, std::size_t>> score(nd);
  for (std::size_t i = 0; i < nd; ++i)
    score[i] = {-(kRef4 * b[3 * i] + kRef8 * std::hypot(b[3 * i + 1], b[3 * i + 2])), i};
  std::sort(score.begin(), score.end());
  constexpr std::size_t kAscents = 3;
  constexpr double kDistinct = 0.5;  // seeds closer than this (SH distance) count as the same
  std::vector<SH9> started;
  Matrix3d best = Matrix3d::Identity();
  double best_f = -2.0;
  for (std::size_t k = 0; k < nd && started.size() < kAscents; ++k) {
    const std::size_t i = score[k].second;
    Matrix3d R = grid.Q[i] * Eigen::AngleAxisd(std::atan2(b[3 * i + 1], b[3 * i + 2]) / 4,
                                               Vector3d::UnitZ()).toRotationMatrix();
    const SH9 s = sh_from_rotation(R);
    bool seen = false;
    for (const SH9& o : started) seen = seen || frame_distance(o, s) < kDistinct;
    if (seen) continue;
    started.push_back(s);
    const double f = ascend(an, R);
    if (f > best_f + 1e-14) {
      best_f = f;
      best = R;
    }
    // a is then within 0.14 (SH distance) of that frame, well inside the frame orbit's reach
    // (about 0.4): the nearest frame is unique there, and no other start can do better.
    if (best_f > 0.99) break;
  }
  return best;
}

SH9 project_to_frame(const SH9& a) { return sh_from_rotation(rotation_from_sh(a)); }

SH9 nearest_frame_with_axis(const SH9& a, const Vector3d& n) {
  Vector3d u;
  if (!normalize_nonzero(n, u)) return project_to_frame(a);
  const Matrix3d Q = rotation_taking_z_to(u);  // Q e_z = +-u
  const SH9 b = sh_rotate(Q.transpose(), a);   // the axis now along z
  const double theta = std::atan2(b[0], b[8]) / 4;
  SH9 f = sh_reference_frame();
  rotate_z_inplace(theta, f);
  return sh_rotate(Q, f);
}

SH9 frame_with_axis(const Vector3d& n) {
  Vector3d u;
  if (!normalize_nonzero(n, u)) return sh_reference_frame();
  return sh_from_rotation(rotation_taking_z_to(u));
}

double frame_distance(const SH9& a, const SH9& b) { return (a - b).norm(); }

SH9 average_frames(const std::vector<SH9>& frames) {
  SH9 sum = SH9::Zero();
  for (const SH9& f : frames) sum += f;
  return project_to_frame(sum);
}

SH9 fit_frame_per_vector(const Vector3d& ti, const std::vector<Vector3d>& others, double collinear_sin) {
  Vector3d e1;
  if (!normalize_nonzero(ti, e1)) return sh_reference_frame();
  std::vector<Vector3d> units;
  for (const Vector3d& o : others) {
    Vector3d u;
    if (normalize_nonzero(o, u)) units.push_back(u);
  }
  SH9 out;
  if (!fit_unit(e1, units, units.size(), collinear_sin, out)) return frame_with_axis(e1);
  return out;
}

SH9 fit_frame_to_vectors(const std::vector<Vector3d>& t, double collinear_sin) {
  std::vector<Vector3d> units;
  for (const Vector3d& v : t) {
    Vector3d u;
    if (normalize_nonzero(v, u)) units.push_back(u);
  }
  if (units.empty()) return sh_reference_frame();
  // Eq. (1) for every vector; a vector with no non-collinear partner (only possible when all are
  // collinear, or at the tolerance) has no determined frame and is left out of eq. (2).
  std::vector<SH9> a;
  for (std::size_t i = 0; i < units.size(); ++i) {
    SH9 ai;
    if (fit_unit(units[i], units, i, collinear_sin, ai)) a.push_back(ai);
  }
  if (a.empty()) return frame_with_axis(units.front());
  return average_frames(a);
}

}  // namespace mhx::frames
