// Cross fields on medial surfaces: transport, Dirichlet Laplace solve, indices, Poincaré–Hopf.
#include "crossfield/cross_field.h"

#include "core/parallel.h"

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>

namespace mhx::crossfield {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Angle in (−π, π].
double wrap(double a) {
  a = std::fmod(a + kPi, 2 * kPi);
  if (a <= 0) a += 2 * kPi;
  return a - kPi;
}

Vec3 any_perpendicular(const Vec3& n) {
  const Vec3 a = std::abs(n.x()) < 0.6 ? Vec3::UnitX() : std::abs(n.y()) < 0.6 ? Vec3::UnitY() : Vec3::UnitZ();
  return (a - a.dot(n) * n).normalized();
}

/// Angle, in vertex j's basis, of vertex i's e1 carried to j's tangent plane by the smallest
/// rotation taking n_i to n_j (the discrete Levi-Civita transport).
double transport_angle(const Vec3& ni, const Vec3& e1i, const Vec3& nj, const Vec3& e1j) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(ni, nj);
  const Vec3 v = q * e1i;
  const Vec3 e2j = nj.cross(e1j);
  return std::atan2(v.dot(e2j), v.dot(e1j));
}

/// Angle in the tangent basis (e1, n × e1) of the projection of d onto the tangent plane.
double tangent_angle(const Vec3& n, const Vec3& e1, const Vec3& d) {
  const Vec3 e2 = n.cross(e1);
  return std::atan2(d.dot(e2), d.dot(e1));
}

/// Positions of a medial surface's vertices, by their index in the surface.
struct SurfacePositions {
  const medial::MedialObject& mo;
  const medial::MedialSurface& s;
  const Vec3& operator()(int i) const { return mo.points[s.points[i]].position; }
};

using Triangle = std::array<int, 3>;
using EdgeMap = std::map<std::pair<int, int>, double>;

/// The surface's triangles of nonzero area, with each one's index in s.triangles.
struct FieldTriangles {
  std::vector<Triangle> tris;
  std::vector<int> original;  // index into s.triangles of each of `tris`
};

/// The triangles of area above 1e-9 of the mean (numerically zero ones carry no direction).
FieldTriangles nondegenerate_triangles(const medial::MedialSurface& s, const SurfacePositions& pos) {
  FieldTriangles out;
  double mean = 0;
  for (const auto& t : s.triangles) mean += (pos(t[1]) - pos(t[0])).cross(pos(t[2]) - pos(t[0])).norm();
  mean /= std::max<size_t>(1, s.triangles.size());
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& q = s.triangles[t];
    if ((pos(q[1]) - pos(q[0])).cross(pos(q[2]) - pos(q[0])).norm() > 1e-9 * mean) {
      out.tris.push_back(q);
      out.original.push_back(static_cast<int>(t));
    }
  }
  return out;
}

/// The number of directed edges used twice the same way, or by more than two triangles.
int misoriented_edges(const std::vector<Triangle>& tris) {
  std::map<std::pair<int, int>, int> uses;
  int bad = 0;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) bad += ++uses[{t[k], t[(k + 1) % 3]}] == 2;
  return bad;
}

/// Per vertex: 1 if some triangle uses it.
std::vector<char> used_vertices(int nv, const std::vector<Triangle>& tris) {
  std::vector<char> used(nv, 0);
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) used[t[k]] = 1;
  return used;
}

/// Sets f.normal (area-weighted) and f.e1 at every vertex; an unused vertex gets the z normal
/// and x tangent. The first used vertex with no normal, or -1.
int set_normals_and_bases(SurfaceCrossField& f, const std::vector<Triangle>& tris, const SurfacePositions& pos,
                          const std::vector<char>& used) {
  const int nv = static_cast<int>(used.size());
  f.normal.assign(nv, Vec3::Zero());
  for (const auto& t : tris) {
    const Vec3 n = (pos(t[1]) - pos(t[0])).cross(pos(t[2]) - pos(t[0]));
    for (int k = 0; k < 3; ++k) f.normal[t[k]] += n;
  }
  f.e1.resize(nv);
  for (int i = 0; i < nv; ++i) {
    if (!used[i]) {
      f.normal[i] = Vec3::UnitZ();
      f.e1[i] = Vec3::UnitX();
      continue;
    }
    if (f.normal[i].norm() == 0) return i;
    f.normal[i].normalize();
    f.e1[i] = any_perpendicular(f.normal[i]);
  }
  return -1;
}

/// Cotangent weight (clamped) of each undirected edge (i < j).
EdgeMap cotangent_weights(const std::vector<Triangle>& tris, const SurfacePositions& pos) {
  EdgeMap weight;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      const Vec3 u = pos(a) - pos(c), v = pos(b) - pos(c);
      const double cot = u.dot(v) / std::max(u.cross(v).norm(), 1e-300);
      weight[{std::min(a, b), std::max(a, b)}] += 0.5 * std::clamp(cot, 1e-3, 1e3);
    }
  return weight;
}

/// Transport angle of each edge of `weight`, from its first vertex's basis to its second's.
EdgeMap transport_angles(const SurfaceCrossField& f, const EdgeMap& weight) {
  EdgeMap rho;
  for (const auto& [e, w] : weight)
    rho[e] = transport_angle(f.normal[e.first], f.e1[e.first], f.normal[e.second], f.e1[e.second]);
  return rho;
}

/// Transport angle from i's basis to j's, along an edge either way.
double rho_of(const EdgeMap& rho, int i, int j) { return i < j ? rho.at({i, j}) : -rho.at({j, i}); }

/// Jump of the cross along the directed edge i -> j, in 4θ units, antisymmetric by construction.
double jump(const SurfaceCrossField& f, const EdgeMap& rho, int i, int j) {
  const int a = std::min(i, j), b = std::max(i, j);
  const double d = wrap(4 * f.theta[b] - 4 * f.theta[a] - 4 * rho.at({a, b}));
  return i < j ? d : -d;
}

/// Σ (k − 1) over the vertices where k > 1 triangle fans meet (the border touching itself):
/// each such vertex counts as k vertices in the Euler characteristic.
int extra_fan_vertices(int nv, const std::vector<Triangle>& tris) {
  const int nt = static_cast<int>(tris.size());
  int extra = 0;
  std::vector<std::vector<int>> around(nv);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) around[tris[t][k]].push_back(t);
  for (int v = 0; v < nv; ++v) {
    const auto& ts = around[v];
    std::vector<int> comp(ts.size());
    for (size_t i = 0; i < ts.size(); ++i) comp[i] = static_cast<int>(i);
    std::function<int(int)> find = [&](int i) { return comp[i] == i ? i : comp[i] = find(comp[i]); };
    for (size_t i = 0; i < ts.size(); ++i)
      for (size_t j = i + 1; j < ts.size(); ++j) {
        int shared = 0;  // vertices the two triangles share besides v
        for (int a : tris[ts[i]])
          for (int b : tris[ts[j]]) shared += a == b && a != v;
        if (shared > 0) comp[find(static_cast<int>(i))] = find(static_cast<int>(j));
      }
    int fans = 0;
    for (size_t i = 0; i < ts.size(); ++i) fans += find(static_cast<int>(i)) == static_cast<int>(i);
    if (fans > 1) extra += fans - 1;
  }
  return extra;
}

/// Fixes the angle at every vertex with a determined frame: the frame's axis nearest the
/// tangent plane after turning one axis onto the normal.
void fix_border_angles(SurfaceCrossField& f, const medial::MedialSurface& s, const frames::FrameSet& frames) {
  const int nv = static_cast<int>(s.points.size());
  f.theta.assign(nv, 0.0);
  f.fixed.assign(nv, 0);
  for (int i = 0; i < nv; ++i) {
    const int fi = frames.frame_of_point[s.points[i]];
    if (fi < 0 || !frames.frames[fi].determined) continue;
    const frames::SH9 onto = frames::nearest_frame_with_axis(frames.frames[fi].sh, f.normal[i]);
    const Eigen::Matrix3d axes = frames::rotation_from_sh(onto);
    int along = 0;  // the axis along the normal; the next one lies in the tangent plane
    for (int k = 1; k < 3; ++k)
      if (std::abs(axes.col(k).dot(f.normal[i])) > std::abs(axes.col(along).dot(f.normal[i]))) along = k;
    f.theta[i] = tangent_angle(f.normal[i], f.e1[i], axes.col((along + 1) % 3));
    f.fixed[i] = 1;
  }
}

/// A connected part with no determined frame on its border is defined up to a rotation: fixes
/// its first vertex at angle 0.
void fix_unanchored_parts(SurfaceCrossField& f, const std::vector<Triangle>& tris, const std::vector<char>& used) {
  const int nv = static_cast<int>(used.size());
  std::vector<int> comp(nv);
  for (int i = 0; i < nv; ++i) comp[i] = i;
  std::function<int(int)> find = [&](int i) { return comp[i] == i ? i : comp[i] = find(comp[i]); };
  for (const auto& t : tris) comp[find(t[1])] = find(t[0]), comp[find(t[2])] = find(t[0]);
  std::vector<char> has_fixed(nv, 0);
  for (int i = 0; i < nv; ++i)
    if (used[i] && f.fixed[i]) has_fixed[find(i)] = 1;
  for (int i = 0; i < nv; ++i)
    if (used[i] && !has_fixed[find(i)]) has_fixed[find(i)] = 1, f.fixed[i] = 1, f.theta[i] = 0;
}

/// The Dirichlet Laplace system of the free unknowns u_i = exp(4iθ_i), as (re, im) pairs:
/// E = Σ w |u_j − r_ij u_i|², r_ij = exp(4iρ_ij), the fixed vertices' part in `rhs`.
struct LaplaceSystem {
  std::vector<int> slot;  // per vertex: its unknown, -1 if fixed or unused
  int nfree = 0;
  Eigen::SparseMatrix<double> A;
  Eigen::VectorXd rhs;
};

/// Numbers the free unknowns: the used vertices that are not fixed.
LaplaceSystem free_unknowns(const SurfaceCrossField& f, const std::vector<char>& used) {
  const int nv = static_cast<int>(used.size());
  LaplaceSystem sys;
  sys.slot.assign(nv, -1);
  for (int i = 0; i < nv; ++i)
    if (!f.fixed[i] && used[i]) sys.slot[i] = sys.nfree++;
  return sys;
}

/// Appends the complex number (re + i im) as the 2x2 block at unknowns (r, c).
void add_block(std::vector<Eigen::Triplet<double>>& trip, int r, int c, double re, double im) {
  trip.emplace_back(2 * r, 2 * c, re), trip.emplace_back(2 * r, 2 * c + 1, -im);
  trip.emplace_back(2 * r + 1, 2 * c, im), trip.emplace_back(2 * r + 1, 2 * c + 1, re);
}

/// Fills sys.A and sys.rhs (sys.nfree > 0), the diagonal regularised by `regularisation` × its mean.
void assemble_laplace(LaplaceSystem& sys, const SurfaceCrossField& f, const EdgeMap& weight, const EdgeMap& rho,
                      double regularisation) {
  const int nfree = sys.nfree;
  const std::vector<int>& slot = sys.slot;
  std::vector<Eigen::Triplet<double>> trip;
  sys.rhs = Eigen::VectorXd::Zero(2 * nfree);
  Eigen::VectorXd& rhs = sys.rhs;
  std::vector<double> diag(nfree, 0.0);
  for (const auto& [e, w] : weight) {
    const auto [i, j] = e;
    const double r = 4 * rho.at(e);
    // Row of u_j: w (u_j − r u_i); row of u_i: w (u_i − conj(r) u_j).
    for (const auto& [row, col, ang] : {std::tuple{j, i, r}, std::tuple{i, j, -r}}) {
      if (slot[row] < 0) continue;
      diag[slot[row]] += w;
      const double cr = std::cos(ang), ci = std::sin(ang);
      if (slot[col] >= 0) {
        add_block(trip, slot[row], slot[col], -w * cr, -w * ci);
      } else {
        const double ur = std::cos(4 * f.theta[col]), ui = std::sin(4 * f.theta[col]);
        rhs[2 * slot[row]] += w * (cr * ur - ci * ui);
        rhs[2 * slot[row] + 1] += w * (cr * ui + ci * ur);
      }
    }
  }
  double mean = 0;
  for (double d : diag) mean += d / nfree;
  for (int k = 0; k < nfree; ++k) add_block(trip, k, k, diag[k] + regularisation * mean, 0);
  sys.A = Eigen::SparseMatrix<double>(2 * nfree, 2 * nfree);
  sys.A.setFromTriplets(trip.begin(), trip.end());
}

/// The harmonic u has its zeros where the boundary data make it small, not where the
/// singularities of a smooth cross field belong: on a disc it is r^4 e^{4i phi}, one zero
/// of order 4 at the centre, which the mesh splits into four close ones. Diffusion and
/// renormalisation steps (u <- (M + tau K)^-1 (M u / |u| + tau b), M the lumped areas, b the
/// fixed border's part) move them apart towards the Ginzburg-Landau minimiser's places (the
/// scheme of Viertel & Osting 2019). Applies params.diffusion_steps of them to x.
void diffuse(Eigen::VectorXd& x, const LaplaceSystem& sys, const std::vector<Triangle>& tris,
             const SurfacePositions& pos, const EdgeMap& weight, const CrossFieldParams& params) {
  const int nfree = sys.nfree;
  std::vector<double> mass(nfree, 0.0);
  double area = 0, edge = 0;
  for (const auto& t : tris) {
    const double a = 0.5 * (pos(t[1]) - pos(t[0])).cross(pos(t[2]) - pos(t[0])).norm();
    area += a;
    for (int k = 0; k < 3; ++k)
      if (sys.slot[t[k]] >= 0) mass[sys.slot[t[k]]] += a / 3;
  }
  for (const auto& [e, w] : weight) edge += (pos(e.first) - pos(e.second)).norm() / static_cast<double>(weight.size());
  Eigen::SparseMatrix<double> M(2 * nfree, 2 * nfree);
  {
    std::vector<Eigen::Triplet<double>> mt;
    for (int k = 0; k < nfree; ++k)
      mt.emplace_back(2 * k, 2 * k, mass[k]), mt.emplace_back(2 * k + 1, 2 * k + 1, mass[k]);
    M.setFromTriplets(mt.begin(), mt.end());
  }
  // One diffusion time (one factorisation), a fraction of the surface's area: a diffusion
  // length of 7 % of its size at the default, and at least two edges.
  const double tau = std::max(params.diffusion_area * area, 4 * edge * edge);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> step(M + tau * sys.A);
  for (int it = 0; it < params.diffusion_steps && step.info() == Eigen::Success; ++it) {
    Eigen::VectorXd un = x;
    for (int k = 0; k < nfree; ++k) {
      const double len = std::hypot(x[2 * k], x[2 * k + 1]);
      if (len > 0) un[2 * k] /= len, un[2 * k + 1] /= len;
    }
    x = step.solve(M * un + tau * sys.rhs);
  }
}

/// Solves for the angles of the free vertices (f.theta); false if the system cannot be factored.
bool solve_free_angles(SurfaceCrossField& f, const std::vector<Triangle>& tris, const SurfacePositions& pos,
                       const EdgeMap& weight, const EdgeMap& rho, const std::vector<char>& used,
                       const CrossFieldParams& params) {
  LaplaceSystem sys = free_unknowns(f, used);
  if (sys.nfree == 0) return true;
  assemble_laplace(sys, f, weight, rho, params.regularisation);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(sys.A);
  if (solver.info() != Eigen::Success) return false;
  Eigen::VectorXd x = solver.solve(sys.rhs);
  if (params.diffusion_steps > 0) diffuse(x, sys, tris, pos, weight, params);
  for (size_t i = 0; i < sys.slot.size(); ++i)
    if (sys.slot[i] >= 0) f.theta[i] = 0.25 * std::atan2(x[2 * sys.slot[i] + 1], x[2 * sys.slot[i]]);
  return true;
}

/// Worst distance of a triangle's index from an integer, and the indices' sum.
struct IndexSums {
  double worst_fraction = 0;
  double sum_index = 0;
};

/// Sets f.index per triangle: (Σ jumps + 4 × holonomy)/2π, an integer number of quarter turns.
IndexSums set_triangle_indices(SurfaceCrossField& f, const FieldTriangles& ft, const EdgeMap& rho,
                               size_t all_triangles) {
  f.index.assign(all_triangles, 0);
  double worst_fraction = 0, sum_index = 0, sum_holonomy = 0;
  for (size_t t = 0; t < ft.tris.size(); ++t) {
    const auto& tri = ft.tris[t];
    double jumps = 0, hol = 0;
    for (int k = 0; k < 3; ++k) {
      jumps += jump(f, rho, tri[k], tri[(k + 1) % 3]);
      hol += rho_of(rho, tri[k], tri[(k + 1) % 3]);
    }
    hol = wrap(hol);
    sum_holonomy += hol;
    const double x = (jumps + 4 * hol) / (2 * kPi);
    const int index = static_cast<int>(std::lround(x));
    f.index[ft.original[t]] = index;
    worst_fraction = std::max(worst_fraction, std::abs(x - index));
    sum_index += index;
  }
  return {worst_fraction, sum_index};
}

/// The border edges a -> b (b -> a not in the mesh), and the third vertex of each directed
/// edge's triangle.
struct BorderGraph {
  std::map<std::pair<int, int>, int> third;  // directed edge -> the third vertex of its triangle
  std::set<std::pair<int, int>> all_border;
  size_t triangles = 0;
};

/// The border graph of the triangles.
BorderGraph border_graph(const std::vector<Triangle>& tris) {
  BorderGraph g;
  g.triangles = tris.size();
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) directed[{t[k], t[(k + 1) % 3]}]++;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) g.third[{t[k], t[(k + 1) % 3]}] = t[(k + 2) % 3];
  for (const auto& [e, n] : directed)
    if (!directed.count({e.second, e.first})) g.all_border.insert(e);
  return g;
}

/// The border edge after u -> v, found by turning about v through v's triangles, so at a
/// vertex where the border touches itself each cycle stays within its own fan of triangles.
std::optional<int> next_border(const BorderGraph& g, int u, int v) {
  int w = g.third.at({u, v});  // the triangle of u -> v goes on with v -> w
  for (size_t guard = 0; guard <= g.triangles; ++guard) {
    if (g.all_border.count({v, w})) return w;
    const auto it = g.third.find({w, v});  // the triangle across v -> w, which has w -> v
    if (it == g.third.end()) return std::nullopt;
    w = it->second;
  }
  return std::nullopt;
}

/// One border loop, as each traversed edge's origin, or why it could not be walked.
struct BorderWalk {
  std::vector<int> loop;
  std::string failure;
};

/// Walks the loop of the first edge not yet walked (removing its edges from `border`) until
/// back on that edge (not merely its first vertex: the border may pass through that vertex
/// more than once).
BorderWalk walk_border_loop(const BorderGraph& g, std::set<std::pair<int, int>>& border, const std::string& mesh_kind) {
  BorderWalk out;
  const auto first = *border.begin();
  border.erase(first);
  int u = first.first, v = first.second;
  out.loop.push_back(u);
  for (;;) {
    const auto w = next_border(g, u, v);
    if (!w) {
      out.failure = "border does not close up at vertex " + std::to_string(v) + mesh_kind;
      return out;
    }
    if (std::make_pair(v, *w) == first) break;
    if (!border.erase({v, *w})) {
      out.failure = "border walk repeats an edge at vertex " + std::to_string(v) + mesh_kind;
      return out;
    }
    out.loop.push_back(v);
    u = v, v = *w;
  }
  return out;
}

/// The interior angle at b of the fan of b's triangles from a -> b round to b -> c.
double interior_angle(const BorderGraph& g, const SurfacePositions& pos, int a, int b, int c) {
  const int nt = static_cast<int>(g.triangles);
  double inner = 0;
  for (int prev = a, w = g.third.at({a, b}), guard = 0;; ++guard) {  // b's fan, from a -> b to b -> c
    inner += std::acos(std::clamp((pos(prev) - pos(b)).normalized().dot((pos(w) - pos(b)).normalized()), -1.0, 1.0));
    const auto across = g.third.find({w, b});  // the triangle across b -> w
    if (w == c || across == g.third.end() || guard > nt) break;
    prev = w;
    w = across->second;
  }
  return inner;
}

/// A border loop's part of the boundary term: (turning of its tangent − turning of the cross)/2π.
double loop_term(const std::vector<int>& loop, const SurfaceCrossField& f, const BorderGraph& g,
                 const SurfacePositions& pos, const EdgeMap& rho) {
  const int m = static_cast<int>(loop.size());
  std::vector<double> alpha(m);
  for (int k = 0; k < m; ++k) {
    const int a = loop[k], b = loop[(k + 1) % m];
    alpha[k] = tangent_angle(f.normal[a], f.e1[a], pos(b) - pos(a));
  }
  double turning = 0, cross_turning = 0;
  for (int k = 0; k < m; ++k) {
    const int a = loop[k], b = loop[(k + 1) % m];
    // The tangent turns at b by (α_b − α_a − ρ_ab) mod 2π; the branch is the one nearest to
    // π − (b's interior angle), which also settles cusps of the border (turns near ±π).
    const int c = loop[(k + 2) % m];
    const double inner = interior_angle(g, pos, a, b, c);
    const double expect = kPi - inner;
    turning += expect + wrap(alpha[(k + 1) % m] - alpha[k] - rho_of(rho, a, b) - expect);
    cross_turning += 0.25 * jump(f, rho, a, b);
  }
  return (turning - cross_turning) / (2 * kPi);
}

/// The boundary term of Poincaré–Hopf over the border loops, oriented as their triangles,
/// counting them in f.loops; nullopt with f.failure set when a loop cannot be walked.
std::optional<double> boundary_term(SurfaceCrossField& f, const std::vector<Triangle>& tris,
                                    const SurfacePositions& pos, const EdgeMap& rho, const std::string& mesh_kind) {
  const BorderGraph g = border_graph(tris);
  std::set<std::pair<int, int>> border = g.all_border;  // not yet walked
  double boundary = 0;
  while (!border.empty()) {
    ++f.loops;
    const BorderWalk walk = walk_border_loop(g, border, mesh_kind);
    if (!walk.failure.empty()) {
      f.failure = walk.failure;
      return std::nullopt;
    }
    boundary += loop_term(walk.loop, f, g, pos, rho);
  }
  return boundary;
}
}  // namespace

std::array<Vec3, 2> SurfaceCrossField::cross(int i) const {
  const Vec3 e2 = normal[i].cross(e1[i]);
  const Vec3 a = std::cos(theta[i]) * e1[i] + std::sin(theta[i]) * e2;
  return {a, normal[i].cross(a)};
}

SurfaceCrossField compute_surface_cross_field(const medial::MedialObject& mo, MedialSurfaceId sid,
                                              const frames::FrameSet& frames, const CrossFieldParams& params) {
  const medial::MedialSurface& s = mo.surfaces[sid.index()];
  SurfaceCrossField f;
  const SurfacePositions pos{mo, s};
  // Triangles of (numerically) zero area carry no direction: the field lives on the others.
  const FieldTriangles ft = nondegenerate_triangles(s, pos);
  const std::vector<Triangle>& tris = ft.tris;
  const int nv = static_cast<int>(s.points.size()), nt = static_cast<int>(tris.size());
  if (nv < 3 || nt < 1) {
    f.failure = "empty mesh";
    return f;
  }
  const std::string mesh_kind = s.remeshed ? "" : " (Voronoi-facet mesh, not re-meshed)";
  // The field needs an oriented manifold: every edge in at most two triangles, opposite ways.
  if (const int bad = misoriented_edges(tris); bad > 0) {
    f.failure = "mesh is not an oriented manifold (" + std::to_string(bad) +
                " edges used twice the same way, or by more than two triangles)" + mesh_kind;
    return f;
  }
  // Normals (area-weighted) and tangent bases.
  const std::vector<char> used = used_vertices(nv, tris);  // vertices of no triangle take no part
  int nused = 0;
  for (char u : used) nused += u;
  if (const int i = set_normals_and_bases(f, tris, pos, used); i >= 0) {
    f.failure = "vertex " + std::to_string(i) + " has no normal (degenerate triangles)" + mesh_kind;
    return f;
  }
  // Undirected edges with cotangent weights (clamped), and their transport angles (i < j).
  const EdgeMap weight = cotangent_weights(tris, pos);
  const EdgeMap rho = transport_angles(f, weight);
  // Euler characteristic of the surface the mesh stands for: a vertex where k triangle fans
  // meet (the border touching itself) counts as k vertices.
  f.euler = nused - static_cast<int>(weight.size()) + nt;
  f.euler += extra_fan_vertices(nv, tris);
  // Boundary values from the frames of the border points; one fixed vertex in each part without.
  fix_border_angles(f, s, frames);
  fix_unanchored_parts(f, tris, used);
  if (!solve_free_angles(f, tris, pos, weight, rho, used, params)) {
    f.failure = "the Laplace system could not be factored";
    return f;
  }
  const IndexSums sums = set_triangle_indices(f, ft, rho, s.triangles.size());
  if (sums.worst_fraction > 1e-6)
    f.failure = "triangle indices are not integers (off by " + std::to_string(sums.worst_fraction) + ")";
  const std::optional<double> boundary = boundary_term(f, tris, pos, rho, mesh_kind);
  if (!boundary) return f;
  f.boundary_term = *boundary;
  f.index_defect = std::abs(sums.sum_index / 4 - (f.euler - *boundary));
  if (f.index_defect > 1e-6 && !s.remeshed)
    f.failure = "Poincare-Hopf fails by " + std::to_string(f.index_defect) +
                ": the surface keeps its Voronoi-facet mesh, which is not a clean manifold";
  return f;
}

CrossField compute_cross_fields(const medial::MedialObject& mo, const frames::FrameSet& frames,
                                const CrossFieldParams& params, const Context& ctx) {
  CrossField cf;
  cf.surfaces.resize(mo.surfaces.size());
  ctx.report("cross fields", 0);
  // Largest surfaces first, so that the two workers finish together.
  std::vector<std::size_t> order(mo.surfaces.size());
  for (std::size_t s = 0; s < order.size(); ++s) order[s] = s;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return mo.surfaces[a].triangles.size() > mo.surfaces[b].triangles.size();
  });
  parallel_for(order.size(), static_cast<std::size_t>(std::max(1, params.threads)), [&](std::size_t, std::size_t k) {
    const std::size_t s = order[k];
    cf.surfaces[s] = compute_surface_cross_field(mo, MedialSurfaceId(static_cast<int>(s)), frames, params);
  }, 2);
  for (const auto& f : cf.surfaces)
    if (f.failure.empty()) cf.max_index_defect = std::max(cf.max_index_defect, f.index_defect);
  ctx.report("cross fields", 1);
  return cf;
}

}  // namespace mhx::crossfield
