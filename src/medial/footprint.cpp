// Footprint maps of faces: the distance to a generator as a closed set, and the growth of the
// ball tangent to a face at a point until it touches another generator (in closed form for a
// plane or a straight edge, else by bracketed Newton steps).
#include "medial/footprint.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

namespace mhx::medial::detail {

namespace {

/// The nearest point to c of generator g taken as a closed set: its interior feet (a face's
/// with the "behind" flag), else a point of its border (a face's border edges and corners,
/// an edge's two ends). Border edges shared by two faces of the same generator are inside it.
struct Nearest {
  double d = std::numeric_limits<double>::infinity();
  Vec3 foot = Vec3::Zero();
  bool interior = false;
  bool behind = false;
  std::optional<Contact> contact;  ///< the interior foot, if any (a start for the next query)
};

/// With `near` (the contact at a nearby point) the interior foot comes from a local search
/// from it (Refiner::contact_from), else from the global one.
Nearest nearest_closed(const Refiner& refiner, int g, const Vec3& c, const Contact* near = nullptr) {
  const auto& model = refiner.model();
  const Generator& gen = refiner.generators().generators[g];
  Nearest n;
  n.contact = near ? refiner.contact_from(g, c, *near) : refiner.contact(g, c);
  if (n.contact) n.d = n.contact->distance, n.foot = n.contact->foot, n.interior = true, n.behind = n.contact->behind;
  auto consider_point = [&](const Vec3& p) {
    if ((c - p).norm() < n.d) n.d = (c - p).norm(), n.foot = p, n.interior = false, n.behind = false;
  };
  auto consider_ends = [&](const geometry::BoundaryEdge& be) {
    for (VertexId v : be.vertices) consider_point(model.vertices[v.index()].point);
  };
  if (gen.kind == EntityKind::Vertex) return n;
  if (gen.kind == EntityKind::Edge) {
    // A closed edge's vertex is no end of it (its projection covers that point too).
    const auto& be = model.edges[gen.members[0]];
    if (!(n.interior && be.vertices[0] == be.vertices[1])) consider_ends(be);
    return n;
  }
  auto member = [&](FaceId f) { return f.valid() && std::count(gen.members.begin(), gen.members.end(), f.value) > 0; };
  for (int f : gen.members)
    for (EdgeId e : model.faces[f].edges) {
      const auto& be = model.edges[e.index()];
      if (be.degenerate || be.seam || (member(be.faces[0]) && member(be.faces[1]))) continue;
      // Skip edges that cannot come closer than what is found (the polyline's box, widened
      // for the arcs between its points).
      const Box3& box = refiner.generators().edge_boxes[e.index()];
      const double margin = 0.05 * be.length + 1e-9 * model.diagonal;
      if ((c - c.cwiseMax(box.min()).cwiseMin(box.max())).norm() > n.d + margin) continue;
      if (const auto foot = refiner.exact().project_to_edge(e, c); foot && foot->distance < n.d)
        n.d = foot->distance, n.foot = foot->point, n.interior = false, n.behind = false;
      consider_ends(be);
    }
  return n;
}

/// Solves dist(q + r m, G) = r for a curved generator G. With the distance to G as a closed
/// set, f(r) = dist − r is continuous and falls monotonically (dist is 1-Lipschitz) from
/// f(0) ≥ 0, so its root is bracketed and found by Newton steps kept inside the bracket, with
/// bisection where a step would leave it. A root whose nearest point is on G's border, or
/// seen from behind a face, is no contact of G (nullopt); so is one beyond `limit`.
/// Plain Newton steps on the interior feet alone overshoot on a circular arc or a cylinder and
/// lose the contact, leaving holes in sheets' footprints.
/// On a free-form face the global projection is the cost: the bracket is found with it, the
/// Newton steps search locally from the previous foot, and the root's foot is checked by a
/// global projection; where the two differ (the nearest foot jumped) the steps are redone
/// with global projections.
std::optional<double> grow_bracketed(const Refiner& refiner, int g, const Vec3& q, const Vec3& m, double r0,
                                     double limit, Vec3* foot) {
  struct Eval {
    double f = 0, df = -1;
    Nearest n;
  };
  auto eval = [&](double r, const Eval* near) {
    const Vec3 c = q + r * m;
    Eval e;
    e.n = nearest_closed(refiner, g, c, near && near->n.contact ? &*near->n.contact : nullptr);
    e.f = e.n.d - r;
    e.df = e.n.d > 0 ? -(e.n.foot - c).dot(m) / e.n.d - 1 : -1;
    return e;
  };
  const double diag = refiner.model().diagonal;
  double lo = 0, hi = std::isfinite(limit) ? limit : (r0 > 0 ? r0 : 0.25 * diag);
  Eval at_hi = eval(hi, nullptr);
  while (at_hi.f > 0) {  // f(lo) > 0 until a hi with f(hi) ≤ 0 is found
    if (std::isfinite(limit)) return std::nullopt;
    lo = hi;
    hi *= 2;
    if (hi > 4 * diag) return std::nullopt;
    at_hi = eval(hi, nullptr);
  }
  // Start inside the bracket from r0 when it is there (a neighbour's radius is a good guess).
  const double start = r0 > lo && r0 < hi ? r0 : hi;
  auto newton = [&](bool local, double lo, double hi, double& r) {
    r = start;
    Eval e = r == hi ? at_hi : eval(r, local ? &at_hi : nullptr);
    for (int it = 0; it < 100; ++it) {
      if (std::abs(e.f) < 1e-14 * std::max(1.0, r) + 1e-15 || hi - lo < 1e-15 * std::max(1.0, hi)) break;
      (e.f > 0 ? lo : hi) = r;
      const double step = std::abs(e.df) > 1e-12 ? r - e.f / e.df : -1;
      r = step > lo && step < hi ? step : 0.5 * (lo + hi);
      const Eval prev = e;
      e = eval(r, local ? &prev : nullptr);
    }
    return e;
  };
  const Generator& gen = refiner.generators().generators[g];
  bool free_form = false;
  if (gen.kind == EntityKind::Face)
    for (int f : gen.members) free_form = free_form || refiner.exact().has_local_search(FaceId(f));
  double r = start;
  Eval e = newton(free_form, lo, hi, r);
  if (free_form) {
    const Eval check = eval(r, nullptr);
    const bool same = check.n.interior == e.n.interior && check.n.behind == e.n.behind &&
                      std::abs(check.n.d - e.n.d) <= 1e-12 * diag && (check.n.foot - e.n.foot).norm() <= 1e-9 * diag;
    e = same ? check : newton(false, lo, hi, r);
  }
  if (!e.n.interior || e.n.behind || std::abs(e.f) > 1e-9 * diag) return std::nullopt;
  if (foot) *foot = e.n.foot;
  return r;
}

}  // namespace

std::optional<double> grow_to(const Refiner& refiner, int g, const Vec3& q, const Vec3& m, double r0, Vec3* foot,
                              double limit) {
  const Generator& gen = refiner.generators().generators[g];
  const auto& model = refiner.model();
  if (gen.kind == EntityKind::Face && model.faces[gen.members[0]].type == geometry::SurfaceType::Plane) {
    const auto& f = model.faces[gen.members[0]];
    // Inside the solid: dist(c, G) = -(c - o)·n; solve -(q + r m - o)·n = r.
    const double den = 1 + m.dot(f.plane_normal);
    if (den < 1e-12) return std::nullopt;  // G parallel to A and facing the same way
    const double r = -(q - f.plane_point).dot(f.plane_normal) / den;
    if (!(r >= 0)) return std::nullopt;
    const auto ct = refiner.contact(g, q + r * m);  // the foot must lie inside the trimmed face
    if (!ct || ct->behind || std::abs(ct->distance - r) > 1e-9 * model.diagonal) return std::nullopt;
    if (foot) *foot = ct->foot;
    return r;
  }
  if (gen.kind == EntityKind::Edge) {
    // Along a straight piece p0 + s d of the edge, |(w + r m)⊥| = r with w = q − p0 and ⊥
    // across d is a quadratic in r: exact for a straight edge, and the start of Newton's method
    // on the chord nearest to q for a curved one (Newton from r = 0 fails next to the edge's end).
    const auto& pl = model.edges[gen.members[0]].polyline;
    if (pl.size() >= 2) {
      size_t k = 0;
      double best = 1e300;
      for (size_t i = 0; i + 1 < pl.size(); ++i) {
        const Vec3 e = pl[i + 1] - pl[i];
        const double t = std::clamp((q - pl[i]).dot(e) / std::max(e.squaredNorm(), 1e-300), 0.0, 1.0);
        const double dist = (q - pl[i] - t * e).norm();
        if (dist < best) best = dist, k = i;
      }
      const Vec3 p0 = pl[k], d = (pl[k + 1] - pl[k]).normalized();
      bool straight = true;
      for (const Vec3& p : pl) straight = straight && ((p - p0) - (p - p0).dot(d) * d).norm() < 1e-9 * model.diagonal;
      const Vec3 w = q - p0, wp = w - w.dot(d) * d, mp = m - m.dot(d) * d;
      const double a = mp.squaredNorm() - 1, b = 2 * wp.dot(mp), c0 = wp.squaredNorm();
      double r = -1;
      if (std::abs(a) < 1e-12) {
        if (std::abs(b) > 1e-300) r = -c0 / b;
      } else if (const double disc = b * b - 4 * a * c0; disc >= 0) {
        const double s1 = (-b - std::sqrt(disc)) / (2 * a), s2 = (-b + std::sqrt(disc)) / (2 * a);
        r = std::min(s1, s2) >= 0 ? std::min(s1, s2) : std::max(s1, s2);
      }
      if (straight) {
        if (!(r >= 0)) return std::nullopt;
        const auto ct = refiner.contact(g, q + r * m);  // strictly inside the edge
        if (!ct || std::abs(ct->distance - r) > 1e-9 * model.diagonal) return std::nullopt;
        if (foot) *foot = ct->foot;
        return r;
      }
      if (r >= 0 && r0 <= 0) r0 = r;
    }
  }
  return grow_bracketed(refiner, g, q, m, r0, limit, foot);
}

Growth FootprintMap::grow(const Eigen::Vector2d& q2) const {
  const Vec3 q = chart_.to3d(refiner_.exact(), q2), m = chart_.inward(refiner_.exact(), q2);
  if (m.norm() == 0) return {};
  Growth best;
  best.r = std::numeric_limits<double>::infinity();
  // Nearest generators first; a ball of radius r tangent at q stays within 2r of q.
  const auto& boxes = refiner_.generators().boxes;
  std::vector<std::pair<double, int>> order;
  for (int g = 0; g < static_cast<int>(mo_.generators.size()); ++g)
    if (g != ga_) order.emplace_back((q - q.cwiseMax(boxes[g].min()).cwiseMin(boxes[g].max())).norm(), g);
  std::sort(order.begin(), order.end());
  for (const auto& [dist, g] : order) {
    if (dist > 2 * best.r) break;
    Vec3 foot;
    const auto r0 = grow_to(refiner_, g, q, m, std::isfinite(best.r) ? best.r : 0.0, &foot, best.r);
    if (!r0) continue;
    // A generator touching A at q itself (its own concave edge) is not a second contact.
    if ((foot - q).norm() < 1e-9 * model_.diagonal) continue;
    if (*r0 < best.r) best = {g, *r0};
  }
  if (!std::isfinite(best.r)) best = {};
  return best;
}

int convex_rim_generator(const Refiner& refiner, int fa, const Vec3& q) {
  const auto& model = refiner.model();
  const double tol = 1e-9 * model.diagonal;
  for (EdgeId e : model.faces[fa].edges) {
    const auto& be = model.edges[e.index()];
    if (be.degenerate || be.seam || be.convexity != geometry::Convexity::Convex || !be.faces[1].valid()) continue;
    const FaceId other = be.faces[0].value == fa ? be.faces[1] : be.faces[0];
    const int g = refiner.generators().face_generator[other.index()];
    if (g < 0) continue;
    const Box3& box = refiner.generators().edge_boxes[e.index()];
    if ((q - q.cwiseMax(box.min()).cwiseMin(box.max())).norm() > 1e-3 * model.diagonal) continue;
    bool on = false;
    for (VertexId v : be.vertices) on = on || (model.vertices[v.index()].point - q).norm() < tol;
    if (!on)
      if (const auto foot = refiner.exact().project_to_edge(e, q)) on = foot->distance < tol;
    if (on) return g;
  }
  return -1;
}

}  // namespace mhx::medial::detail
