// In/out tests for a face's (u, v) from its wires' pcurves, for the exact queries
// (exact_geometry.cpp). OpenCASCADE types: include only in .cpp files that use OpenCASCADE.
#pragma once
#include <Geom2d_Curve.hxx>
#include <Geom_Surface.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Face.hxx>
#include <gp_Pnt2d.hxx>
#include <gp_Vec2d.hxx>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "geometry/geometry.h"

namespace mhx::geometry {

/// In/out for a face's (u, v) from its wires' pcurves. A uniform grid answers for cells the wires
/// do not come near; elsewhere the even-odd rule over the chords of the point's grid row decides,
/// corrected by the lens between each circular arc and its chord, so it is exact next to lines
/// and circles. Points within an edge's tolerance of it are on it (not outside). Next to other
/// curves, within twice their chords' sag, OpenCASCADE decides (`Unknown`).
class FaceClassifier {
 public:
  enum State : char { Out = 0, In = 1, Unknown = 2 };
  enum class Kind : char { Line, Arc, Curve };
  /// A chord of a wire: the edge itself (Line), a chord of a circular arc (Arc: decided exactly
  /// with the circle), or a chord of another curve (Curve: OCCT decides within `band`).
  struct Segment {
    gp_Pnt2d a, b;
    Kind kind = Kind::Line;
    double tol = 0;            ///< the edge's tolerance in (u, v): points that near are on it
    double band = 0;           ///< Curve: twice the chord's sag; Arc: the sag
    gp_Pnt2d centre;           ///< Arc: the circle
    double radius = 0;
    bool bulge_left = false;   ///< Arc: the arc lies left of a -> b
    /// Curve: the pcurve and its parameters at a and b, when the piece between them is a graph
    /// over the chord (then decided exactly through its lens, as an arc's); else null.
    Handle(Geom2d_Curve) curve;
    double ta = 0, tb = 0;
  };
  /// nullptr when the wires' sag bands are too wide for the grid (then OCCT decides everything).
  static std::shared_ptr<const FaceClassifier> make(const std::vector<std::vector<Segment>>& loops, double on_tol,
                                                          double pad, double u_period, double v_period) {
    auto c = std::make_shared<FaceClassifier>();
    c->u_period_ = u_period, c->v_period_ = v_period;
    return c->build(loops, on_tol, pad) ? c : nullptr;
  }

  /// The wires as closed polygons (chord start points), in (u, v).
  const std::vector<std::vector<gp_Pnt2d>>& polygons() const { return polygons_; }

  State classify(double u, double v) const {
    wrap(u, range_[0], range_[1], u_period_);
    wrap(v, range_[2], range_[3], v_period_);
    const int x = cell(u, u0_, du_), y = cell(v, v0_, dv_);
    if (x < 0 || y < 0 || x >= kN || y >= kN) return Out;
    const int c = x * kN + y;
    if (state_[c] != Unknown) return static_cast<State>(state_[c]);
    // inside = (inside the chord polygon) xor (inside the lens between an arc and its chord).
    bool lens = false;
    for (int k = near_begin_[c]; k < near_begin_[c + 1]; ++k) {
      const Segment& s = segments_[near_[k]];
      const double ex = s.b.X() - s.a.X(), ey = s.b.Y() - s.a.Y(), len2 = ex * ex + ey * ey;
      const double t = len2 > 0 ? std::clamp(((u - s.a.X()) * ex + (v - s.a.Y()) * ey) / len2, 0.0, 1.0) : 0.0;
      const double d = std::hypot(u - (s.a.X() + t * ex), v - (s.a.Y() + t * ey));
      switch (s.kind) {
        case Kind::Line:
          if (d <= s.tol) return In;  // on the border, within the edge's tolerance: not outside
          break;
        case Kind::Arc: {
          if (d > s.band + s.tol) break;
          const double pu = u - s.centre.X(), pv = v - s.centre.Y(), rho = std::hypot(pu, pv);
          const double au = s.a.X() - s.centre.X(), av = s.a.Y() - s.centre.Y();
          const double bu = s.b.X() - s.centre.X(), bv = s.b.Y() - s.centre.Y();
          const double turn = au * bv - av * bu;  // the chord's arc turns this way about the centre
          const bool within = (au * pv - av * pu) * turn >= 0 && (pu * bv - pv * bu) * turn >= 0;
          if (within && std::abs(rho - s.radius) <= s.tol) return In;  // on the arc, within tolerance
          const bool left = ex * (v - s.a.Y()) - ey * (u - s.a.X()) > 0;
          if (rho < s.radius && left == s.bulge_left && within) lens = !lens;
          break;
        }
        case Kind::Curve: {
          if (d > 2 * s.tol + s.band) break;
          if (s.curve.IsNull()) return Unknown;  // next to the border: OCCT decides
          const CurveSide side = curve_side(s, u, v, on_tol_);
          if (side == CurveSide::On) return In;  // on the border, within the edge's tolerance
          if (side == CurveSide::Lens) lens = !lens;
          break;
        }
      }
    }
    return (even_odd(u, v, y) != lens) ? In : Out;
  }

 private:
  enum class CurveSide { Outside, Lens, On };
  /// Where (u, v) lies against a curve piece that is a graph over its chord: the curve point on
  /// the chord's normal through (u, v) (Newton in the pcurve's parameter, kept in the bracket)
  /// and the two offsets from the chord tell whether it is between chord and curve (the lens),
  /// on the curve (within OpenCASCADE's classifier's tolerance, as it would decide) or neither.
  static CurveSide curve_side(const Segment& s, double u, double v, double on_tol) {
    const double ex = s.b.X() - s.a.X(), ey = s.b.Y() - s.a.Y(), len2 = ex * ex + ey * ey;
    if (!(len2 > 0)) return CurveSide::Outside;
    const double tp = ((u - s.a.X()) * ex + (v - s.a.Y()) * ey) / len2;
    if (tp < 0 || tp > 1) return CurveSide::Outside;  // past the chord's ends: its neighbours' lens
    double lo = s.ta, hi = s.tb, t = s.ta + tp * (s.tb - s.ta);
    gp_Pnt2d c;
    for (int it = 0; it < 40; ++it) {
      gp_Vec2d d1;
      s.curve->D1(t, c, d1);
      const double g = ((c.X() - s.a.X()) * ex + (c.Y() - s.a.Y()) * ey) / len2 - tp;
      if (std::abs(g) < 1e-14) break;
      (g < 0 ? lo : hi) = t;  // lo stays on a's side of the root, hi on b's
      const double dg = (d1.X() * ex + d1.Y() * ey) / len2;
      const double next = dg != 0 ? t - g / dg : 0.5 * (lo + hi);
      const bool inside = (next - lo) * (next - hi) < 0;
      t = inside ? next : 0.5 * (lo + hi);
      if (std::abs(hi - lo) < 1e-15 * (std::abs(s.ta) + std::abs(s.tb) + 1)) break;
    }
    const double len = std::sqrt(len2);
    const double off_curve = (ex * (c.Y() - s.a.Y()) - ey * (c.X() - s.a.X())) / len;
    const double off_point = (ex * (v - s.a.Y()) - ey * (u - s.a.X())) / len;
    if (std::abs(off_point - off_curve) <= on_tol) return CurveSide::On;
    const bool between = off_curve > 0 ? (off_point > 0 && off_point < off_curve) : (off_point < 0 && off_point > off_curve);
    return between ? CurveSide::Lens : CurveSide::Outside;
  }

  static constexpr int kN = 96;
  static int cell(double t, double t0, double dt) { return static_cast<int>(std::floor((t - t0) / dt)); }
  /// Brings a periodic parameter outside the wires' range [t0, t1] in by whole periods.
  static void wrap(double& t, double t0, double t1, double period) {
    if (period <= 0 || (t >= t0 && t <= t1)) return;
    const double s = t < t0 ? t + period * std::ceil((t0 - t) / period) : t - period * std::ceil((t - t1) / period);
    if (s >= t0 && s <= t1) t = s;
  }

  /// Even-odd rule with a ray towards +u, over the chords whose v-range overlaps row y.
  bool even_odd(double u, double v, int y) const {
    bool inside = false;
    for (int k = row_begin_[y]; k < row_begin_[y + 1]; ++k) {
      const Segment& s = segments_[row_[k]];
      const double ax = s.a.X(), ay = s.a.Y(), bx = s.b.X(), by = s.b.Y();
      if ((ay > v) != (by > v) && u < (bx - ax) * (v - ay) / (by - ay) + ax) inside = !inside;
    }
    return inside;
  }

  bool build(const std::vector<std::vector<Segment>>& loops, double on_tol, double pad) {
    on_tol_ = on_tol;
    for (const auto& l : loops) {
      polygons_.emplace_back();
      for (const auto& sg : l) polygons_.back().push_back(sg.a);
    }
    for (const auto& l : loops) segments_.insert(segments_.end(), l.begin(), l.end());
    if (segments_.empty()) return false;
    u0_ = v0_ = 1e300;
    double u1 = -1e300, v1 = -1e300, band = on_tol;
    for (const auto& s : segments_) {
      for (const gp_Pnt2d& p : {s.a, s.b})
        u0_ = std::min(u0_, p.X()), v0_ = std::min(v0_, p.Y()), u1 = std::max(u1, p.X()), v1 = std::max(v1, p.Y());
      band = std::max(band, s.band + 2 * s.tol);
    }
    range_ = {u0_, u1, v0_, v1};
    pad += band;  // arcs bulge past their chords by up to their sag
    u0_ -= pad, v0_ -= pad, u1 += pad, v1 += pad;
    du_ = (u1 - u0_) / kN, dv_ = (v1 - v0_) / kN;
    // Cells within `reach` cells of a chord hold it in their near list; the rest see no wire.
    const int reach = 1 + static_cast<int>(std::ceil(band / std::min(du_, dv_)));
    if (reach > 4) return false;
    std::vector<std::vector<int>> near(kN * kN), rows(kN);
    for (int i = 0; i < static_cast<int>(segments_.size()); ++i) {
      const Segment& s = segments_[i];
      const int ya = std::clamp(cell(std::min(s.a.Y(), s.b.Y()), v0_, dv_), 0, kN - 1);
      const int yb = std::clamp(cell(std::max(s.a.Y(), s.b.Y()), v0_, dv_), 0, kN - 1);
      for (int y = ya; y <= yb; ++y) rows[y].push_back(i);
      const double ex = s.b.X() - s.a.X(), ey = s.b.Y() - s.a.Y();
      const int steps = 2 + static_cast<int>(4 * std::max(std::abs(ex) / du_, std::abs(ey) / dv_));
      for (int k = 0; k <= steps; ++k) {
        const double t = static_cast<double>(k) / steps;
        const int cu = cell(s.a.X() + t * ex, u0_, du_), cv = cell(s.a.Y() + t * ey, v0_, dv_);
        for (int x = cu - reach; x <= cu + reach; ++x)
          for (int y = cv - reach; y <= cv + reach; ++y)
            if (x >= 0 && y >= 0 && x < kN && y < kN && (near[x * kN + y].empty() || near[x * kN + y].back() != i))
              near[x * kN + y].push_back(i);
      }
    }
    row_begin_.assign(1, 0);
    for (const auto& r : rows) row_.insert(row_.end(), r.begin(), r.end()), row_begin_.push_back(static_cast<int>(row_.size()));
    near_begin_.assign(1, 0);
    state_.assign(kN * kN, Unknown);
    for (int c = 0; c < kN * kN; ++c) {
      near_.insert(near_.end(), near[c].begin(), near[c].end());
      near_begin_.push_back(static_cast<int>(near_.size()));
      if (near[c].empty()) {
        const int x = c / kN, y = c % kN;
        state_[c] = even_odd(u0_ + (x + 0.5) * du_, v0_ + (y + 0.5) * dv_, y) ? In : Out;
      }
    }
    return true;
  }

  std::vector<Segment> segments_;
  std::vector<std::vector<gp_Pnt2d>> polygons_;
  std::vector<int> row_, row_begin_;    ///< chords per grid row (v band), CSR
  std::vector<int> near_, near_begin_;  ///< chords near each cell, CSR
  std::vector<char> state_;             ///< In / Out for cells no chord comes near, else Unknown
  double u0_ = 0, v0_ = 0, du_ = 1, dv_ = 1, on_tol_ = 0;
  double u_period_ = 0, v_period_ = 0;  ///< of periodic surfaces; 0 otherwise
  std::array<double, 4> range_{};       ///< the wires' u and v ranges
};

/// The face's wires in its (u, v) domain, sampled from the edges' pcurves in wire order, as a
/// FaceClassifier; null if a wire does not close up in (u, v). `edge_tol` holds every edge's
/// tolerance (by `emap`'s index).
std::shared_ptr<const FaceClassifier> make_face_classifier(const TopoDS_Face& face, const Handle(Geom_Surface)& surface,
                                                            const TopTools_IndexedMapOfShape& emap,
                                                            const std::vector<double>& edge_tol,
                                                            const BoundaryModel& model);

}  // namespace mhx::geometry
