// Exact refinement of medial ball centres: Gauss–Newton on "equidistant from these generators",
// growing the contact set whenever another generator turns out closer.
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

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
          best = Contact{g, EntityRef::face(FaceId(f)), foot->point, foot->distance, foot->behind};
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

double box_distance(const Box3& b, const Vec3& p) {
  if (b.isEmpty()) return 0;
  return (p - p.cwiseMax(b.min()).cwiseMin(b.max())).norm();
}

}  // namespace

Refined Refiner::refine(const Vec3& c0, std::vector<int> set) const {
  Refined out;
  Vec3 c = c0;
  std::sort(set.begin(), set.end());
  set.erase(std::unique(set.begin(), set.end()), set.end());
  const int ngen = static_cast<int>(gens_.generators.size());
  const double diag = model_.diagonal;
  std::vector<Contact> contacts;
  for (int outer = 0; outer < 6; ++outer) {
    // Gauss–Newton on d_i(c) - d_0(c) = 0 with the minimum-norm step.
    for (int it = 0; it < 16; ++it) {
      contacts.clear();
      for (int g : set)
        if (auto ct = contact(g, c)) {
          if (ct->behind) return out;  // moved outside the solid
          contacts.push_back(*ct);
        }
      if (contacts.size() < 2) return out;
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
      c += step;
    }
    if (contacts.size() < 2) return out;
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
    if (!moved) {
      contacts.clear();
      for (int g : set)
        if (auto ct = contact(g, c)) {
          if (ct->behind) return out;
          contacts.push_back(*ct);
        }
      break;
    }
    if (outer == 5) return out;
  }
  if (contacts.size() < 2) return out;
  double rmin = contacts[0].distance, rmax = rmin;
  for (const auto& ct : contacts) rmin = std::min(rmin, ct.distance), rmax = std::max(rmax, ct.distance);
  if (rmax - rmin > tol_ || !(rmin > 1e-9 * diag)) return out;
  if (box_distance(model_.bbox, c) > 1e-9 * diag) return out;
  // Contacts whose feet coincide are one contact: keep the lower-dimensional entity.
  std::vector<Contact> unique;
  for (const auto& ct : contacts) {
    bool merged = false;
    for (auto& u : unique)
      if ((u.foot - ct.foot).norm() < 10 * tol_) {
        if (static_cast<int>(ct.entity.kind) > static_cast<int>(u.entity.kind)) u = ct;
        merged = true;
      }
    if (!merged) unique.push_back(ct);
  }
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
