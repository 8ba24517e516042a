// Exact refinement of medial ball centres: Gauss–Newton on "equidistant from these generators",
// growing the contact set whenever another generator turns out closer.
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "medial/medial_internal.h"

namespace mhx::medial::detail {

Refiner::Refiner(const geometry::BoundaryModel& model, const geometry::ExactGeometry& exact, const GeneratorSet& gens,
                 double tolerance)
    : model_(model), exact_(exact), gens_(gens), tol_(tolerance) {}

std::optional<Contact> Refiner::contact(int g, const Vec3& c) const {
  const Generator& gen = gens_.generators[g];
  std::optional<Contact> best;
  switch (gen.kind) {
    case EntityKind::Face:
      for (int f : gen.members) {
        const auto foot = exact_.project_to_face(FaceId(f), c);
        if (foot && (!best || foot->distance < best->distance))
          best = Contact{g, EntityRef::face(FaceId(f)), foot->point, foot->distance, foot->behind, foot->uv};
      }
      break;
    case EntityKind::Edge: {
      const auto foot = exact_.project_to_edge(EdgeId(gen.members[0]), c);
      if (foot) best = Contact{g, EntityRef::edge(EdgeId(gen.members[0])), foot->point, foot->distance};
      break;
    }
    case EntityKind::Vertex: {
      const Vec3& p = model_.vertices[gen.members[0]].point;
      best = Contact{g, EntityRef::vertex(VertexId(gen.members[0])), p, (c - p).norm()};
      break;
    }
  }
  return best;
}

std::optional<Contact> Refiner::contact_from(int g, const Vec3& c, const Contact& near) const {
  if (near.generator != g || near.entity.kind != EntityKind::Face) return contact(g, c);
  const FaceId f(near.entity.index);
  if (!exact_.has_local_search(f)) return contact(g, c);  // closed forms: cheap, and every member face
  if (const auto foot = exact_.project_to_face_from(f, c, near.uv))
    return Contact{g, near.entity, foot->point, foot->distance, foot->behind, foot->uv};
  return contact(g, c);
}

int constraint_rank(const std::vector<Vec3>& dirs) {
  if (dirs.size() < 2) return 0;
  Eigen::MatrixXd J(dirs.size() - 1, 3);
  for (size_t i = 1; i < dirs.size(); ++i) J.row(i - 1) = (dirs[i] - dirs[0]).transpose();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
  const auto& s = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < s.size(); ++i) rank += s[i] > 0.02 ? 1 : 0;  // unit directions: ~1 degree apart
  return rank;
}

namespace {

bool contains_id(const std::vector<EdgeId>& v, int id) { return std::count(v.begin(), v.end(), EdgeId(id)) > 0; }
bool contains_id(const std::vector<VertexId>& v, int id) { return std::count(v.begin(), v.end(), VertexId(id)) > 0; }

double box_distance(const Box3& b, const Vec3& p) {
  if (b.isEmpty()) return 0;
  return (p - p.cwiseMax(b.min()).cwiseMin(b.max())).norm();
}

}  // namespace

bool Refiner::incident(EntityRef a, EntityRef b) const {
  if (static_cast<int>(a.kind) > static_cast<int>(b.kind)) std::swap(a, b);
  using K = EntityKind;
  if (a.kind == K::Face && b.kind == K::Face) {  // joined by a smooth edge
    for (EdgeId e : model_.faces[a.index].edges) {
      const auto& be = model_.edges[e.index()];
      if (be.convexity == geometry::Convexity::Smooth && (be.faces[0].value == b.index || be.faces[1].value == b.index))
        return true;
    }
    return false;
  }
  if (a.kind == K::Face && b.kind == K::Edge) return contains_id(model_.faces[a.index].edges, b.index);
  if (a.kind == K::Face && b.kind == K::Vertex) return contains_id(model_.faces[a.index].vertices, b.index);
  if (a.kind == K::Edge && b.kind == K::Vertex) {
    const auto& v = model_.edges[a.index].vertices;
    return v[0].value == b.index || v[1].value == b.index;
  }
  return false;
}

Refined Refiner::ball_at(const Vec3& c) const {
  Refined out;
  std::vector<Contact> all;
  double r = std::numeric_limits<double>::infinity();
  std::vector<std::pair<double, int>> order;
  for (int g = 0; g < static_cast<int>(gens_.generators.size()); ++g) order.emplace_back(box_distance(gens_.boxes[g], c), g);
  std::sort(order.begin(), order.end());
  for (const auto& [d, g] : order) {
    if (d > r + tol_) break;
    const auto ct = contact(g, c);
    if (!ct) continue;
    if (ct->behind && ct->distance < r + tol_) return out;
    if (ct->behind) continue;
    all.push_back(*ct);
    r = std::min(r, ct->distance);
  }
  for (const auto& ct : all)
    if (ct.distance <= r + tol_) out.contacts.push_back(ct);
  if (out.contacts.size() < 2 || !std::isfinite(r)) return out;
  // Outside the solid past a convex edge or vertex no face foot is "behind": compare with the
  // exact distance to every boundary entity.
  if (std::abs(exact_.distance_to_boundary_fast(c) - r) > tol_) {
    out.contacts.clear();
    return out;
  }
  std::sort(out.contacts.begin(), out.contacts.end(), [](const Contact& a, const Contact& b) { return a.generator < b.generator; });
  std::vector<Vec3> dirs;
  for (const auto& ct : out.contacts) dirs.push_back((ct.foot - c) / std::max(ct.distance, 1e-300));
  out.valid = true;
  out.c = c;
  out.r = r;
  out.rank = constraint_rank(dirs);
  return out;
}

Refined Refiner::refine(const Vec3& c0, std::vector<int> set) const {
  Refined out;
  Vec3 c = c0;
  std::sort(set.begin(), set.end());
  set.erase(std::unique(set.begin(), set.end()), set.end());
  const int ngen = static_cast<int>(gens_.generators.size());
  const double diag = model_.diagonal;

  // Contacts of x with every generator of `set`; false if x is outside the solid. With `near`
  // (the contacts at a nearby point, one per generator of `set`), by local searches from them.
  std::vector<Contact> contacts;
  auto evaluate = [&](const Vec3& x, std::vector<Contact>& cts, const std::vector<Contact>* near = nullptr) {
    std::vector<Contact> out;
    for (size_t k = 0; k < set.size(); ++k) {
      const int g = set[k];
      const bool has_near = near && near->size() == set.size() && (*near)[k].generator == g;
      if (auto ct = has_near ? contact_from(g, x, (*near)[k]) : contact(g, x)) {
        if (ct->behind) return false;
        out.push_back(*ct);
      }
    }
    cts = std::move(out);
    return true;
  };
  // Whether two contact lists name the same feet (to within a share of the tolerance).
  auto same_contacts = [&](const std::vector<Contact>& a, const std::vector<Contact>& b) {
    if (a.size() != b.size()) return false;
    for (size_t k = 0; k < a.size(); ++k)
      if (a[k].generator != b[k].generator || !(a[k].entity == b[k].entity) ||
          std::abs(a[k].distance - b[k].distance) > 1e-3 * tol_ || (a[k].foot - b[k].foot).norm() > tol_)
        return false;
    return true;
  };
  // The Gauss–Newton steps search locally from the previous feet (a global projection onto a
  // free-form face is the cost); the contacts are then checked globally, and where a foot
  // jumped the steps are redone with global projections.
  bool local = true;
  // The generator nearest to c that is not among `cts` (-1 if none).
  auto nearest_other = [&](const std::vector<Contact>& cts, double bound) {
    int best = -1;
    double bd = bound;
    for (int g = 0; g < ngen; ++g) {
      if (std::any_of(cts.begin(), cts.end(), [&](const Contact& k) { return k.generator == g; })) continue;
      if (box_distance(gens_.boxes[g], c) >= bd) continue;
      const auto ct = contact(g, c);
      if (ct && !ct->behind && ct->distance < bd) bd = ct->distance, best = g;
    }
    return best;
  };

  if (!evaluate(c, contacts)) return out;
  for (int outer = 0; outer < 8; ++outer) {
    // A generator whose foot left it (c crossed into a neighbour's region) is replaced by the
    // nearest other generator.
    while (contacts.size() < set.size() || contacts.size() < 2) {
      set.clear();
      for (const auto& k : contacts) set.push_back(k.generator);
      const int g = nearest_other(contacts, 2 * diag);
      if (g < 0) return out;
      set.push_back(g);
      std::sort(set.begin(), set.end());
      if (!evaluate(c, contacts)) return out;
      if (set.size() > static_cast<size_t>(ngen)) return out;
    }
    // Gauss–Newton on d_i(c) - d_0(c) = 0 with the minimum-norm step, backtracking so that
    // the point stays inside the solid and every generator keeps its foot.
    for (int it = 0; it < 16; ++it) {
      const size_t m = contacts.size();
      Eigen::MatrixXd J(m - 1, 3);
      Eigen::VectorXd f(m - 1);
      const Vec3 t0 = (contacts[0].foot - c) / std::max(contacts[0].distance, 1e-300);
      double worst = 0;
      for (size_t i = 1; i < m; ++i) {
        const Vec3 ti = (contacts[i].foot - c) / std::max(contacts[i].distance, 1e-300);
        J.row(i - 1) = (t0 - ti).transpose();
        f[i - 1] = contacts[i].distance - contacts[0].distance;
        worst = std::max(worst, std::abs(f[i - 1]));
      }
      if (worst < 1e-3 * tol_) break;
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeFullU | Eigen::ComputeFullV);
      svd.setThreshold(1e-6);
      Vec3 step = -svd.solve(f);
      const double limit = 0.5 * contacts[0].distance;
      if (step.norm() > limit) step *= limit / step.norm();
      std::vector<Contact> trial;
      bool accepted = false;
      for (int half = 0; half < 6 && !accepted; ++half, step *= 0.5)
        accepted = evaluate(c + step, trial, local ? &contacts : nullptr) && trial.size() == set.size();
      if (!accepted) break;  // leave it to the set update below
      c += 2 * step;         // undo the last halving of the loop
      contacts = std::move(trial);
    }
    if (contacts.size() < 2 || contacts.size() < set.size()) continue;
    double r = contacts[0].distance;
    for (const auto& ct : contacts) r = std::min(r, ct.distance);
    // Any other generator as close or closer joins the set.
    bool moved = false;
    for (int g = 0; g < ngen; ++g) {
      if (std::binary_search(set.begin(), set.end(), g)) continue;
      if (box_distance(gens_.boxes[g], c) > r + tol_) continue;
      const auto ct = contact(g, c);
      if (!ct || ct->distance > r + tol_) continue;
      if (ct->behind) return out;  // outside the solid
      set.insert(std::upper_bound(set.begin(), set.end(), g), g);
      if (ct->distance < r - tol_) moved = true;
    }
    const std::vector<Contact> stepped = contacts;
    if (!evaluate(c, contacts)) return out;
    if (local && !moved && !same_contacts(stepped, contacts)) {
      local = false;
      continue;
    }
    if (!moved) break;
    if (outer == 7) return out;
  }
  if (contacts.size() < 2 || contacts.size() < set.size()) return out;
  double rmin = contacts[0].distance, rmax = rmin;
  for (const auto& ct : contacts) rmin = std::min(rmin, ct.distance), rmax = std::max(rmax, ct.distance);
  if (rmax - rmin > tol_ || !(rmin > 1e-9 * diag)) return out;
  if (box_distance(model_.bbox, c) > 1e-9 * diag) return out;
  // Contacts whose feet coincide are one contact: keep the lower-dimensional entity. Where a
  // face meets its own concave edge the distances agree to second order only, so the feet
  // are compared with a tolerance of the order of sqrt(tol * r).
  const double same_foot = std::max(10 * tol_, std::min(1e-4 * diag, 0.05 * rmin));
  std::vector<Contact> unique;
  for (const auto& ct : contacts) {
    auto same = std::find_if(unique.begin(), unique.end(), [&](const Contact& u) {
      return (u.foot - ct.foot).norm() < same_foot && incident(u.entity, ct.entity);
    });
    if (same == unique.end()) {
      unique.push_back(ct);
    } else if (static_cast<int>(ct.entity.kind) > static_cast<int>(same->entity.kind)) {
      out.merged.push_back(same->generator);
      *same = ct;
    } else {
      out.merged.push_back(ct.generator);
    }
  }
  std::sort(out.merged.begin(), out.merged.end());
  if (unique.size() < 2) return out;
  std::vector<Vec3> dirs;
  for (const auto& ct : unique) dirs.push_back((ct.foot - c) / ct.distance);
  out.valid = true;
  out.c = c;
  out.r = 0.5 * (rmin + rmax);
  out.contacts = std::move(unique);
  std::sort(out.contacts.begin(), out.contacts.end(), [](const Contact& a, const Contact& b) { return a.generator < b.generator; });
  out.rank = constraint_rank(dirs);
  return out;
}

}  // namespace mhx::medial::detail
