// Fitting an elementary surface to a B-spline or Bezier face. Planes come from the poles
// (GeomLib_IsPlanarSurface); spheres and circles are algebraic least-squares fits; a cylinder's
// axis is the direction its normals are square to; a cone's or torus's axis is the line that all
// its normal lines meet, the least-squares line of their linear line complex (Pottmann and
// Randrup, "Rotational and helical surface approximation for reverse engineering", Computing
// 1998), and its meridian section is then a line or a circle. A fit counts only when the old
// surface stays within the tolerance of it on a grid finer than its knot spans and on the edges.
// (OpenCASCADE 7.6's ShapeCustom_Surface::ConvertToAnalytical is no help here: it takes a plane
// only as a bilinear patch, a cylinder, cone or torus only when the face closes round its axis,
// misses spheres and throws at a cone's apex.)
#include "geometry/canonical_fit.h"

#include <BRep_Tool.hxx>
#include <Eigen/Dense>
#include <ElSLib.hxx>
#include <GeomLib_IsPlanarSurface.hxx>
#include <Geom_BSplineSurface.hxx>
#include <Geom_ConicalSurface.hxx>
#include <Geom_Curve.hxx>
#include <Geom_CylindricalSurface.hxx>
#include <Geom_Plane.hxx>
#include <Geom_RectangularTrimmedSurface.hxx>
#include <Geom_SphericalSurface.hxx>
#include <Geom_ToroidalSurface.hxx>
#include <Standard_Failure.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <algorithm>
#include <cmath>
#include <functional>
#include <gp_Ax3.hxx>
#include <limits>
#include <vector>

namespace mhx::geometry::canonical {

namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kTwoPi = 2 * M_PI;

/// x moved by whole periods to lie within half a period of `near`.
double nearest_period(double x, double near, double period) { return x + period * std::round((near - x) / period); }

/// Angle difference wrapped into [-pi, pi].
double wrapped(double d) { return d - kTwoPi * std::round(d / kTwoPi); }

gp_Pnt2d foot_parameters(const GeomAdaptor_Surface& s, const gp_Pnt& p) {
  double u = 0, v = 0;
  switch (s.GetType()) {
    case GeomAbs_Plane:
      ElSLib::Parameters(s.Plane(), p, u, v);
      break;
    case GeomAbs_Cylinder:
      ElSLib::Parameters(s.Cylinder(), p, u, v);
      break;
    case GeomAbs_Cone:
      ElSLib::Parameters(s.Cone(), p, u, v);
      break;
    case GeomAbs_Sphere:
      ElSLib::Parameters(s.Sphere(), p, u, v);
      break;
    case GeomAbs_Torus:
      ElSLib::Parameters(s.Torus(), p, u, v);
      break;
    default:
      throw Standard_Failure("not an elementary surface");
  }
  return {u, v};
}

/// Unit normal of `s` (a Geom_Surface or an adaptor) at `uv`; none where a first derivative,
/// times the box's extent in its parameter, is below 1e-8 of the other (a pole, an apex) or the
/// two are parallel.
template <class Surface>
std::optional<gp_Dir> normal_at(const Surface& s, const gp_Pnt2d& uv, const UvBox& box) {
  gp_Pnt p;
  gp_Vec du, dv;
  s.D1(uv.X(), uv.Y(), p, du, dv);
  const double a = du.Magnitude() * (box.u2 - box.u1), b = dv.Magnitude() * (box.v2 - box.v1);
  const gp_Vec n = du.Crossed(dv);
  if (!(std::min(a, b) > 1e-8 * std::max(a, b)) || !(n.Magnitude() > 1e-8 * du.Magnitude() * dv.Magnitude())) {
    return std::nullopt;
  }
  return gp_Dir(n);
}

/// Knot spans of a B-spline surface over [a, b] in u (or v); 1 for a Bezier surface.
int knot_spans(const Handle(Geom_Surface) & basis, bool in_u, double a, double b) {
  const auto bs = Handle(Geom_BSplineSurface)::DownCast(basis);
  if (bs.IsNull()) return 1;
  const int n = in_u ? bs->NbUKnots() : bs->NbVKnots();
  int spans = 0;
  for (int i = 1; i < n; ++i) {
    const double k0 = in_u ? bs->UKnot(i) : bs->VKnot(i), k1 = in_u ? bs->UKnot(i + 1) : bs->VKnot(i + 1);
    spans += k1 > a && k0 < b;
  }
  return std::max(spans, 1);
}

/// Samples of the old surface on a grid of the box, moved to their centroid and divided by their
/// largest distance from it (so that the fits are well conditioned at any model size).
struct Cloud {
  gp_Pnt centre;
  double scale = 0;
  std::vector<Vector3d> x;      ///< every sample, normalised
  std::vector<Vector3d> xn, n;  ///< the samples that have a normal, and their unit normals
  gp_Pnt world(const Vector3d& y) const { return gp_Pnt(centre.XYZ() + scale * gp_XYZ(y.x(), y.y(), y.z())); }
};

Cloud sample_cloud(const Handle(Geom_Surface) & s, const UvBox& box, int n) {
  std::vector<gp_Pnt> points;
  std::vector<std::optional<gp_Dir>> normals;
  gp_XYZ sum(0, 0, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const gp_Pnt2d uv = box.at(i / (n - 1.0), j / (n - 1.0));
      points.push_back(s->Value(uv.X(), uv.Y()));
      normals.push_back(normal_at(*s, uv, box));
      sum += points.back().XYZ();
    }
  }
  Cloud c;
  c.centre = gp_Pnt(sum / static_cast<double>(points.size()));
  for (const auto& p : points) c.scale = std::max(c.scale, p.Distance(c.centre));
  if (!(c.scale > 0)) return c;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const gp_XYZ y = (points[i].XYZ() - c.centre.XYZ()) / c.scale;
    c.x.emplace_back(y.X(), y.Y(), y.Z());
    if (!normals[i]) continue;
    c.xn.push_back(c.x.back());
    c.n.emplace_back(normals[i]->X(), normals[i]->Y(), normals[i]->Z());
  }
  return c;
}

gp_Dir dir(const Vector3d& d) { return gp_Dir(d.x(), d.y(), d.z()); }

/// Unit normal of the least-squares plane through `points`.
Vector3d plane_normal(const std::vector<Vector3d>& points) {
  Vector3d mean = Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Matrix3d cov = Matrix3d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  return Eigen::SelfAdjointEigenSolver<Matrix3d>(cov).eigenvectors().col(0);
}

// The least-squares systems have a fixed number of columns: libgmsh exports its own copies of
// Eigen's decompositions of dynamic-size matrices, and an executable's copy of the same symbol
// would serve Gmsh too, with other allocation settings (under the sanitizers it frees memory the
// other copy allocated).

/// Centre and radius (x, y, r) of the algebraic least-squares circle through `p`.
std::optional<Vector3d> fit_circle(const std::vector<Vector2d>& p) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> a(p.size(), 3);
  Eigen::VectorXd b(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    a.row(i) << 2 * p[i].x(), 2 * p[i].y(), 1;
    b(i) = p[i].squaredNorm();
  }
  const Vector3d s = a.colPivHouseholderQr().solve(b);
  const double r2 = s(2) + s.head<2>().squaredNorm();
  if (!(r2 > 0)) return std::nullopt;
  return Vector3d(s(0), s(1), std::sqrt(r2));
}

/// Centre and radius of the algebraic least-squares sphere through the cloud.
std::optional<std::pair<Vector3d, double>> fit_sphere_centre(const Cloud& c) {
  Eigen::Matrix<double, Eigen::Dynamic, 4> a(c.x.size(), 4);
  Eigen::VectorXd b(c.x.size());
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    a.row(i) << 2 * c.x[i].x(), 2 * c.x[i].y(), 2 * c.x[i].z(), 1;
    b(i) = c.x[i].squaredNorm();
  }
  const Eigen::Vector4d s = a.colPivHouseholderQr().solve(b);
  const double r2 = s(3) + s.head<3>().squaredNorm();
  if (!(r2 > 0)) return std::nullopt;
  return std::make_pair(Vector3d(s.head<3>()), std::sqrt(r2));
}

/// Whether the old surface's points along `side` (fractions of the box from `from` to `to`) stay
/// within `tol` of the first one; that point in `pole`.
bool collapsed(const Handle(Geom_Surface) & s, const UvBox& box, gp_Pnt2d from, gp_Pnt2d to, double tol, gp_Pnt& pole) {
  const gp_Pnt2d a = box.at(from.X(), from.Y());
  pole = s->Value(a.X(), a.Y());
  for (int k = 1; k <= 8; ++k) {
    const double f = k / 8.0;
    const gp_Pnt2d q = box.at(from.X() + f * (to.X() - from.X()), from.Y() + f * (to.Y() - from.Y()));
    if (s->Value(q.X(), q.Y()).Distance(pole) > tol) return false;
  }
  return true;
}

/// Whether the old surface's box closes on itself in u (or v): its two sides coincide within tol.
bool closes(const Handle(Geom_Surface) & s, const UvBox& box, bool in_u, double tol) {
  for (int k = 0; k <= 8; ++k) {
    const double f = k / 8.0;
    const gp_Pnt2d a = in_u ? box.at(0, f) : box.at(f, 0), b = in_u ? box.at(1, f) : box.at(f, 1);
    if (s->Value(a.X(), a.Y()).Distance(s->Value(b.X(), b.Y())) > tol) return false;
  }
  return true;
}

/// The axis a sphere fitted to the face gets: through a pole of the old surface (a side of the
/// box that is one point), else square to the iso-curve that closes on itself (the face goes round
/// the axis), else square to the face's mean normal (the face lies about the equator).
gp_Dir sphere_axis(const Handle(Geom_Surface) & s, const UvBox& box, const Cloud& c, const gp_Pnt& centre, double tol) {
  const gp_Pnt2d sides[4][2] = {{{0, 0}, {1, 0}}, {{0, 1}, {1, 1}}, {{0, 0}, {0, 1}}, {{1, 0}, {1, 1}}};
  for (const auto& side : sides) {
    gp_Pnt pole;
    if (collapsed(s, box, side[0], side[1], tol, pole) && pole.Distance(centre) > tol)
      return gp_Dir(gp_Vec(centre, pole));
  }
  for (const bool in_u : {true, false}) {
    if (!closes(s, box, in_u, tol)) continue;
    std::vector<Vector3d> loop;
    for (int k = 0; k < 16; ++k) {
      const gp_Pnt2d q = in_u ? box.at(k / 16.0, 0.5) : box.at(0.5, k / 16.0);
      const gp_Pnt p = s->Value(q.X(), q.Y());
      loop.emplace_back(p.X(), p.Y(), p.Z());
    }
    return dir(plane_normal(loop));
  }
  Vector3d m = Vector3d::Zero();
  for (const auto& n : c.n) m += n;
  if (!(m.norm() > 0)) return gp::DZ();
  m.normalize();
  Eigen::Index least = 0;
  m.cwiseAbs().minCoeff(&least);
  return dir(m.cross(Vector3d::Unit(least)).normalized());
}

/// The line all the cloud's normal lines meet, in the least-squares sense: with the normal line
/// through x along n in Plücker coordinates (n, x × n), the axis (a, a') with |a| = 1 minimises
/// the sum of (a · (x × n) + a' · n)^2. Returns a point of it and its unit direction; none when
/// the normals span no more than a plane (then it is a plane or cylinder).
std::optional<std::pair<Vector3d, Vector3d>> rotation_axis(const Cloud& c) {
  Eigen::Matrix<double, 6, 6> m = Eigen::Matrix<double, 6, 6>::Zero();
  for (std::size_t i = 0; i < c.n.size(); ++i) {
    Eigen::Matrix<double, 6, 1> v;
    v << c.xn[i].cross(c.n[i]), c.n[i];
    m += v * v.transpose();
  }
  const Matrix3d a = m.topLeftCorner<3, 3>(), b = m.topRightCorner<3, 3>(), cc = m.bottomRightCorner<3, 3>();
  const Eigen::SelfAdjointEigenSolver<Matrix3d> ec(cc);
  if (!(ec.eigenvalues()(0) > 1e-9 * ec.eigenvalues()(2))) return std::nullopt;
  const Matrix3d c_inv =
      ec.eigenvectors() * ec.eigenvalues().cwiseInverse().asDiagonal() * ec.eigenvectors().transpose();
  const Matrix3d schur = a - b * c_inv * b.transpose();
  const Vector3d d = Eigen::SelfAdjointEigenSolver<Matrix3d>(schur).eigenvectors().col(0).normalized();
  const Vector3d moment = -c_inv * b.transpose() * d;
  return std::make_pair(Vector3d(d.cross(moment)), d);
}

/// The cloud in the meridian half-plane of axis (point, dir): (height along it, distance from it).
std::vector<Vector2d> meridian(const Cloud& c, const Vector3d& point, const Vector3d& d) {
  std::vector<Vector2d> out;
  for (const auto& x : c.x) {
    const Vector3d r = x - point;
    const double z = r.dot(d);
    out.emplace_back(z, (r - z * d).norm());
  }
  return out;
}

Handle(Geom_ElementarySurface) fit_cylinder(const Cloud& c) {
  if (c.n.size() < 6) return nullptr;
  Matrix3d m = Matrix3d::Zero();
  for (const auto& n : c.n) m += n * n.transpose();
  const Eigen::SelfAdjointEigenSolver<Matrix3d> es(m);
  const Vector3d d = es.eigenvectors().col(0), e1 = es.eigenvectors().col(1), e2 = es.eigenvectors().col(2);
  std::vector<Vector2d> section;
  for (const auto& x : c.x) section.emplace_back(x.dot(e1), x.dot(e2));
  const auto circle = fit_circle(section);
  if (!circle) return nullptr;
  const Vector3d origin = circle->x() * e1 + circle->y() * e2;
  return new Geom_CylindricalSurface(gp_Ax3(c.world(origin), dir(d)), c.scale * circle->z());
}

Handle(Geom_ElementarySurface) fit_cone(const Cloud& c) {
  const auto axis = rotation_axis(c);
  if (!axis) return nullptr;
  const auto [point, d] = *axis;
  const std::vector<Vector2d> zr = meridian(c, point, d);
  Vector2d mean = Vector2d::Zero();
  for (const auto& p : zr) mean += p;
  mean /= static_cast<double>(zr.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : zr) cov += (p - mean) * (p - mean).transpose();
  const Vector2d line = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors().col(1);
  const double semi = std::atan(line.y() / line.x());  // the radius grows by tan(semi) along the axis
  if (!(std::abs(semi) > 1e-9 && std::abs(semi) < M_PI / 2 - 1e-9) || !(mean.y() > 0)) return nullptr;
  return new Geom_ConicalSurface(gp_Ax3(c.world(point + mean.x() * d), dir(d)), semi, c.scale * mean.y());
}

Handle(Geom_ElementarySurface) fit_torus(const Cloud& c) {
  const auto axis = rotation_axis(c);
  if (!axis) return nullptr;
  const auto [point, d] = *axis;
  std::vector<Vector2d> rz;
  for (const auto& p : meridian(c, point, d)) rz.emplace_back(p.y(), p.x());
  const auto circle = fit_circle(rz);  // (major radius, height, minor radius)
  if (!circle || !(circle->x() > circle->z())) return nullptr;
  return new Geom_ToroidalSurface(gp_Ax3(c.world(point + circle->y() * d), dir(d)), c.scale * circle->x(),
                                  c.scale * circle->z());
}

/// Whether every sample of the cloud is within `tol` of `s` (a quick test before the fine one).
bool near_cloud(const Handle(Geom_ElementarySurface) & s, const Cloud& c, double tol) {
  const GeomAdaptor_Surface adaptor(s);
  for (const auto& x : c.x) {
    const gp_Pnt p = c.world(x);
    const gp_Pnt2d uv = foot_parameters(adaptor, p);
    if (!(p.Distance(adaptor.Value(uv.X(), uv.Y())) <= tol)) return false;
  }
  return true;
}

/// Reverses s's u direction where its normal is against the old surface's at the first grid point
/// where both have one; false if there is none.
bool orient(const Handle(Geom_ElementarySurface) & s, const Handle(Geom_Surface) & old, const UvBox& box) {
  for (int k = 0; k < 25; ++k) {
    const gp_Pnt2d q = box.at(0.5 + 0.4 * ((k % 5) - 2) / 2.0, 0.5 + 0.4 * ((k / 5) - 2) / 2.0);
    const auto n_old = normal_at(*old, q, box);
    const ParameterMap map(old, box, s, 0);
    const gp_Pnt p = old->Value(q.X(), q.Y());
    const auto n_new = normal_at(map.surface(), map.raw(p), box);
    if (!n_old || !n_new) continue;
    if (n_old->Dot(*n_new) < 0) s->UReverse();
    return true;
  }
  return false;
}

/// Turns a surface of revolution about its axis so that u = 0 falls at the smallest u the face's
/// box reaches (a full turn's seam stays where the old one was).
void align_seam(const Handle(Geom_ElementarySurface) & s, const Handle(Geom_Surface) & old, const UvBox& box,
                double tol) {
  if (s->IsKind(STANDARD_TYPE(Geom_Plane))) return;
  const ParameterMap map(old, box, s, tol);
  double u_min = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) {
      const gp_Pnt2d q = box.at(i / 10.0, j / 10.0);
      if (const auto uv = map.from_centre(q, map.old_point(q))) u_min = std::min(u_min, uv->X());
    }
  }
  if (!std::isfinite(u_min)) return;
  gp_Ax3 pos = s->Position();
  pos.SetXDirection(gp_Dir(std::cos(u_min) * gp_Vec(pos.XDirection()) + std::sin(u_min) * gp_Vec(pos.YDirection())));
  s->SetPosition(pos);
}

/// Whether the angles about the axis of `map`'s surface wind round it inside the grid (a pole or
/// apex inside the face, which the face's topology would need an edge for). Cells with a corner
/// on the axis are skipped, but a grid point on it that is not on the box's side is a winding.
bool winds_round_axis(const ParameterMap& map, const std::vector<std::vector<gp_Pnt>>& grid) {
  const std::size_t nu = grid.size(), nv = grid[0].size();
  std::vector<std::vector<std::optional<double>>> angle(nu, std::vector<std::optional<double>>(nv));
  for (std::size_t i = 0; i < nu; ++i) {
    for (std::size_t j = 0; j < nv; ++j) {
      if (!map.on_axis(grid[i][j])) {
        angle[i][j] = map.raw(grid[i][j]).X();
      } else if (i > 0 && j > 0 && i + 1 < nu && j + 1 < nv) {
        return true;
      }
    }
  }
  for (std::size_t i = 0; i + 1 < nu; ++i) {
    for (std::size_t j = 0; j + 1 < nv; ++j) {
      const std::optional<double> corner[4] = {angle[i][j], angle[i + 1][j], angle[i + 1][j + 1], angle[i][j + 1]};
      if (!corner[0] || !corner[1] || !corner[2] || !corner[3]) continue;
      double turn = 0;
      for (int k = 0; k < 4; ++k) turn += wrapped(*corner[(k + 1) % 4] - *corner[k]);
      if (std::abs(turn) > M_PI) return true;
    }
  }
  return false;
}

/// Largest distance from the old surface (on a grid of the box with four points per knot span)
/// and from the face's edges and vertices to the new surface; infinity where the normals disagree
/// or the face winds round the axis.
double deviation(const TopoDS_Face& face, const Handle(Geom_Surface) & old, const Handle(Geom_Surface) & basis,
                 const UvBox& box, const gp_Trsf& to_local, const ParameterMap& map) {
  const auto& s = map.surface();
  const auto distance = [&](const gp_Pnt& p) {
    const gp_Pnt2d uv = map.raw(p);
    return p.Distance(s.Value(uv.X(), uv.Y()));
  };
  const int nu = std::clamp(4 * knot_spans(basis, true, box.u1, box.u2) + 1, 17, 65);
  const int nv = std::clamp(4 * knot_spans(basis, false, box.v1, box.v2) + 1, 17, 65);
  double worst = 0;
  std::vector<std::vector<gp_Pnt>> grid(nu, std::vector<gp_Pnt>(nv));
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      const gp_Pnt2d q = box.at(i / (nu - 1.0), j / (nv - 1.0));
      grid[i][j] = map.old_point(q);
      worst = std::max(worst, distance(grid[i][j]));
      const auto n_old = normal_at(*old, q, box);
      const auto n_new = map.on_axis(grid[i][j]) ? std::nullopt : normal_at(s, map.raw(grid[i][j]), box);
      if (n_old && n_new && n_old->Dot(*n_new) <= 0) return std::numeric_limits<double>::infinity();
    }
  }
  if (map.has_axis() && winds_round_axis(map, grid)) return std::numeric_limits<double>::infinity();
  for (TopExp_Explorer ex(face, TopAbs_EDGE); ex.More(); ex.Next()) {
    const TopoDS_Edge& edge = TopoDS::Edge(ex.Current());
    TopLoc_Location loc;
    double f = 0, l = 0;
    const Handle(Geom_Curve) curve = BRep_Tool::Curve(edge, loc, f, l);
    if (curve.IsNull()) continue;
    const gp_Trsf t = to_local * loc.Transformation();
    for (int k = 0; k <= 32; ++k)
      worst = std::max(worst, distance(curve->Value(f + (l - f) * k / 32.0).Transformed(t)));
  }
  for (TopExp_Explorer ex(face, TopAbs_VERTEX); ex.More(); ex.Next()) {
    worst = std::max(worst, distance(BRep_Tool::Pnt(TopoDS::Vertex(ex.Current())).Transformed(to_local)));
  }
  return worst;
}

}  // namespace

ParameterMap::ParameterMap(const Handle(Geom_Surface) & old_surface, const UvBox& box,
                           const Handle(Geom_ElementarySurface) & new_surface, double axis_tolerance)
    : old_(old_surface), box_(box), new_(new_surface), axis_tolerance_(axis_tolerance) {
  has_axis_ = new_.GetType() == GeomAbs_Sphere || new_.GetType() == GeomAbs_Cone;
  axis_ = gp_Lin(new_surface->Position().Axis());
}

gp_Pnt2d ParameterMap::raw(const gp_Pnt& p) const { return foot_parameters(new_, p); }

gp_Pnt2d ParameterMap::next(const gp_Pnt& p, const gp_Pnt2d& near) const {
  const gp_Pnt2d r = raw(p);
  double u = r.X(), v = r.Y();
  if (new_.IsUPeriodic()) u = on_axis(p) ? near.X() : nearest_period(u, near.X(), new_.UPeriod());
  if (new_.IsVPeriodic()) v = nearest_period(v, near.Y(), new_.VPeriod());
  return {u, v};
}

std::optional<gp_Pnt2d> ParameterMap::from_centre(const gp_Pnt2d& q, const gp_Pnt& p) const {
  const gp_Pnt2d c = box_.centre();
  const gp_Pnt start = old_point(c);
  if (on_axis(start) || on_axis(p)) return std::nullopt;
  gp_Pnt2d uv = raw(start);
  constexpr int kSteps = 32;
  for (int k = 1; k <= kSteps; ++k) {
    const double f = k / static_cast<double>(kSteps);
    const gp_Pnt point = k == kSteps ? p : old_point(gp_Pnt2d(c.XY() + f * (q.XY() - c.XY())));
    if (on_axis(point)) return std::nullopt;
    uv = next(point, uv);
  }
  return uv;
}

Handle(Geom_ElementarySurface) fit_elementary(const TopoDS_Face& face, const Handle(Geom_Surface) & surface,
                                              const UvBox& box, const gp_Trsf& to_local, double tolerance) {
  Handle(Geom_Surface) basis = surface;
  if (const auto trimmed = Handle(Geom_RectangularTrimmedSurface)::DownCast(surface); !trimmed.IsNull()) {
    basis = trimmed->BasisSurface();
  }
  const Cloud cloud = sample_cloud(surface, box, 11);
  if (!(cloud.scale > 0)) return nullptr;
  const std::function<Handle(Geom_ElementarySurface)()> candidates[] = {
      [&]() -> Handle(Geom_ElementarySurface) {
        const GeomLib_IsPlanarSurface planar(basis, tolerance);
        return planar.IsPlanar() ? new Geom_Plane(planar.Plan()) : nullptr;
      },
      [&]() -> Handle(Geom_ElementarySurface) {
        const auto sphere = fit_sphere_centre(cloud);
        if (!sphere) return nullptr;
        const gp_Pnt centre = cloud.world(sphere->first);
        return new Geom_SphericalSurface(gp_Ax3(centre, sphere_axis(surface, box, cloud, centre, tolerance)),
                                         cloud.scale * sphere->second);
      },
      [&] { return fit_cylinder(cloud); },
      [&] { return fit_cone(cloud); },
      [&] { return fit_torus(cloud); },
  };
  for (const auto& candidate : candidates) {
    try {
      const Handle(Geom_ElementarySurface) s = candidate();
      if (s.IsNull() || !near_cloud(s, cloud, tolerance) || !orient(s, surface, box)) continue;
      align_seam(s, surface, box, tolerance);
      if (deviation(face, surface, basis, box, to_local, ParameterMap(surface, box, s, tolerance)) <= tolerance)
        return s;
    } catch (const Standard_Failure&) {
      // A degenerate fit (zero radius, an axis along the X direction): try the next kind.
    }
  }
  return nullptr;
}

}  // namespace mhx::geometry::canonical
