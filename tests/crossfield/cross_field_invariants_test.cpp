// Stages 3–4 invariants on every model of the binary's set: Poincaré–Hopf on every surface, a
// field on every surface, oriented-manifold sheets, tangent orthonormal crosses, Type-2 lines
// that span their surface.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "network/singularities.h"
#include "pipeline_cache.h"
#include "test_support.h"

using namespace mhx;
using test::fields_run;

namespace {

/// Whether a sheet mesh is a clean oriented manifold: no edge used twice the same way.
bool oriented_manifold(const medial::MedialSurface& s) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : s.triangles)
    for (int k = 0; k < 3; ++k)
      if (++uses[{t[k], t[(k + 1) % 3]}] > 1) return false;
  return true;
}

}  // namespace

class FieldsOnEveryModel : public ::testing::TestWithParam<std::string> {};

// Σ indices = χ − (turning of the border tangent − turning of the cross)/2π, surface by
// surface; a field is skipped only on a sheet whose stage-2 mesh is not a clean manifold.
TEST_P(FieldsOnEveryModel, PoincareHopfHoldsOnEverySurface) {
  const auto& run = fields_run(GetParam());
  const auto& mo = run.medial;
  int computed = 0;
  for (size_t s = 0; s < mo.surfaces.size(); ++s) {
    const auto& f = run.crossfield.surfaces[s];
    if (!f.failure.empty()) {
      EXPECT_TRUE(!mo.surfaces[s].remeshed || !oriented_manifold(mo.surfaces[s]))
          << "surface " << s << " failed on a clean mesh: " << f.failure;
      continue;
    }
    ++computed;
    EXPECT_LT(f.index_defect, 1e-9) << "surface " << s;
    int sum = 0;
    for (int i : f.index) sum += i;
    EXPECT_NEAR(sum / 4.0, f.euler - f.boundary_term, 1e-9) << "surface " << s;
    // The boundary term is a whole number of quarter turns.
    EXPECT_NEAR(4 * f.boundary_term, std::round(4 * f.boundary_term), 1e-9) << "surface " << s;
  }
  EXPECT_GT(computed, static_cast<int>(mo.surfaces.size()) * 2 / 3);
  EXPECT_LT(run.crossfield.max_index_defect, 1e-9);
}

// Every sheet mesh is an oriented manifold (stage 2 leaves out the triangles that are not),
// so every surface gets a field.
TEST_P(FieldsOnEveryModel, EverySurfaceHasAField) {
  const auto& run = fields_run(GetParam());
  for (size_t s = 0; s < run.crossfield.surfaces.size(); ++s)
    EXPECT_EQ(run.crossfield.surfaces[s].failure, "") << "surface " << s;
}

// Sheet meshes leave stage 2 as oriented manifolds.
TEST_P(FieldsOnEveryModel, SheetMeshesAreOrientedManifolds) {
  const auto& mo = fields_run(GetParam()).medial;
  for (size_t s = 0; s < mo.surfaces.size(); ++s) EXPECT_TRUE(oriented_manifold(mo.surfaces[s])) << "surface " << s;
}

// Crosses are unit, tangent to their surface and orthogonal; fixed ones come from frames.
TEST_P(FieldsOnEveryModel, CrossesAreTangentOrthonormal) {
  const auto& run = fields_run(GetParam());
  for (const auto& f : run.crossfield.surfaces) {
    if (!f.failure.empty()) continue;
    for (size_t i = 0; i < f.theta.size(); ++i) {
      const auto c = f.cross(static_cast<int>(i));
      EXPECT_NEAR(c[0].norm(), 1, 1e-9);
      EXPECT_NEAR(c[0].dot(c[1]), 0, 1e-9);
      EXPECT_NEAR(c[0].dot(f.normal[i]), 0, 1e-9);
    }
  }
}

// Every Type-2 line runs from one boundary face of its surface, through the singular point,
// to the other, along touching vectors: both ends at the same distance (the radius).
TEST_P(FieldsOnEveryModel, TypeTwoLinesSpanTheirSurface) {
  const auto& run = fields_run(GetParam());
  geometry::ExactGeometry exact(run.solid, run.boundary);
  for (const auto& l : run.singularities.lines) {
    if (l.type != network::SingularityType::Type2) continue;
    ASSERT_EQ(l.polyline.size(), 3u);
    const double ra = (l.polyline[0] - l.polyline[1]).norm(), rb = (l.polyline[2] - l.polyline[1]).norm();
    EXPECT_NEAR(ra, rb, 0.05 * (ra + rb) + 1e-9);
    EXPECT_LT(exact.distance_to_boundary_fast(l.polyline[0]), 1e-9 * run.boundary.diagonal);
    EXPECT_LT(exact.distance_to_boundary_fast(l.polyline[2]), 1e-9 * run.boundary.diagonal);
  }
}

INSTANTIATE_TEST_SUITE_P(Models, FieldsOnEveryModel, ::testing::ValuesIn(test::models()),
                         [](const auto& info) { return test::model_name(info.param); });
