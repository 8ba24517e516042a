// Band-4 spherical-harmonic (SH) representation of cube frames: 3 orthogonal axes up to the
// 24 cube symmetries, stored as the 9 real SH coefficients of x^4+y^4+z^4 rotated by the frame
// (Huang et al. 2011, "Boundary aligned smooth 3D cross-frame field"; Ray et al. 2016,
// "Practical 3D frame field generation"), plus rotation, projection and fitting to vectors.
#pragma once
#include <Eigen/Dense>
#include <vector>

namespace mhx::frames {

// Conventions (pinned by tests/frames/test_sh_frame.cpp):
//  * Basis: real, orthonormal band-4 spherical harmonics on the unit sphere
//    (integral over the sphere of Y_i*Y_j = delta_ij, no Condon-Shortley phase), ordered
//    Y_{4,-4} .. Y_{4,4}; index 4+m (m>0) goes with cos(m*phi), 4-m with sin(m*phi), e.g.
//    Y_{4,4} = (3/16) sqrt(35/pi) (x^4 - 6x^2y^2 + y^4), Y_{4,-4} = (3/4) sqrt(35/pi) xy(x^2-y^2).
//  * Reference (axis-aligned) frame: (0,0,0,0,sqrt(7/12),0,0,0,sqrt(5/12)), unit norm, and
//    sh_eval(reference, d) = (15/4) sqrt(7/(12 pi)) * (x^4+y^4+z^4 - 3/5) for unit d.
//  * Rotation: sh_rotation(R) * a are the coefficients of d -> f_a(R^T d), i.e. the function is
//    rotated actively by R; sh_rotation(R1*R2) = sh_rotation(R1)*sh_rotation(R2).
//  * A frame given by a rotation R has its axes along the columns of R:
//    sh_from_rotation(R) = sh_rotation(R) * sh_reference_frame().
//  * Every "frame" returned by this module is a unit-norm 9-vector on the frame orbit.

/// 9 real band-4 SH coefficients, ordered Y_{4,-4} .. Y_{4,4}.
using SH9 = Eigen::Matrix<double, 9, 1>;
/// 9x9 matrix acting on SH9 coefficient vectors.
using SHMatrix = Eigen::Matrix<double, 9, 9>;

/// Default tolerance (sine of the angle) below which two vectors count as collinear in fitting.
inline constexpr double kCollinearSin = 1e-6;

/// \brief The axis-aligned frame (0,0,0,0,sqrt(7/12),0,0,0,sqrt(5/12)).
SH9 sh_reference_frame();

/// \brief The 9 basis functions Y_{4,-4}..Y_{4,4} evaluated at a unit direction.
SH9 sh_basis(const Eigen::Vector3d& unit_dir);

/// \brief Evaluates sum_i a_i Y_i(unit_dir).
double sh_eval(const SH9& a, const Eigen::Vector3d& unit_dir);

/// \brief Closed-form 9x9 matrix of the rotation by angle theta (radians) about +z.
SHMatrix sh_rotation_z(double theta);

/// \brief 9x9 orthogonal matrix mapping the coefficients of f to those of f(R^T .), R a rotation.
SHMatrix sh_rotation(const Eigen::Matrix3d& R);

/// \brief Same as sh_rotation(R) * a, computed without forming the 9x9 matrix.
SH9 sh_rotate(const Eigen::Matrix3d& R, const SH9& a);

/// \brief The frame whose axes are the columns of the rotation R.
SH9 sh_from_rotation(const Eigen::Matrix3d& R);

/// \brief A proper rotation (det +1) whose columns are the axes of the frame nearest to a
/// (one of the 24 equivalent answers). The zero vector gives the identity.
Eigen::Matrix3d rotation_from_sh(const SH9& a);

/// \brief The unit-norm frame nearest to a (maximises <a, frame>): screens a fixed grid of axis
/// directions with the closed form of nearest_frame_with_axis, then runs Newton ascents on the
/// rotation group from the best 3 distinct seeds. Deterministic. Zero gives the reference.
SH9 project_to_frame(const SH9& a);

/// \brief Closed-form nearest frame to a among the frames having one axis along unit vector n.
SH9 nearest_frame_with_axis(const SH9& a, const Eigen::Vector3d& n);

/// \brief A deterministic frame with one axis along n (n and -n give the same frame unless
/// n is horizontal, i.e. n.z() == 0); used when the rotation about n is unknown.
SH9 frame_with_axis(const Eigen::Vector3d& n);

/// \brief Euclidean distance ||a - b|| between coefficient vectors.
double frame_distance(const SH9& a, const SH9& b);

/// \brief Eq. (2) of Ray et al.: the projection to a frame of the sum of the given frames
/// (the reference frame if the list is empty or the sum vanishes).
SH9 average_frames(const std::vector<SH9>& frames);

/// \brief Eq. (1): the frame a_i fitted to vector ti: for each of `others` not collinear with ti,
/// the frame {ti, ti x tj, (ti x tj) x ti} (normalised); those are averaged and projected.
/// If none qualifies, frame_with_axis(ti). Zero vectors are ignored; zero ti gives the reference.
SH9 fit_frame_per_vector(const Eigen::Vector3d& ti, const std::vector<Eigen::Vector3d>& others,
                         double collinear_sin = kCollinearSin);

/// \brief Eqs. (1)+(2): fits a_i for every t_i against all the others, then average_frames of the
/// a_i. If all nonzero vectors are collinear (or there is only one), frame_with_axis(first
/// nonzero vector); if there is none, the reference frame.
SH9 fit_frame_to_vectors(const std::vector<Eigen::Vector3d>& t, double collinear_sin = kCollinearSin);

}  // namespace mhx::frames
