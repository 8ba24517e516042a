// Cross fields on the built-in models: surfaces with holes and failures, and the diffusion steps
// that spread the disc's singularities.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "network/singularities.h"
#include "pipeline_cache.h"
#include "test_support.h"

using namespace mhx;
using test::fields_run;

// Surfaces with holes (the plate with holes' mid-surface) get a field, and the failed ones
// are named with a reason.
TEST(CrossField, SurfacesWithHolesAndFailures) {
  const auto& run = fields_run("builtin:plate_holes");
  int holes = 0;
  for (const auto& f : run.crossfield.surfaces) {
    EXPECT_TRUE(f.failure.empty()) << f.failure;
    holes += f.loops > 1;
  }
  EXPECT_GT(holes, 0);
  EXPECT_TRUE(run.report["crossfield"]["failed_surfaces"].empty());
  // The report lists exactly the surfaces without a field, each with its id and a reason
  // (on the plate with a boss, whatever that list holds).
  const auto& pb = fields_run("builtin:plate_boss");
  const auto& listed = pb.report["crossfield"]["failed_surfaces"];
  std::vector<int> failed;
  for (size_t s = 0; s < pb.crossfield.surfaces.size(); ++s)
    if (!pb.crossfield.surfaces[s].failure.empty()) failed.push_back(static_cast<int>(s));
  ASSERT_EQ(listed.size(), failed.size());
  for (size_t k = 0; k < failed.size(); ++k) {
    EXPECT_EQ(listed[k]["surface"].get<int>(), failed[k]);
    EXPECT_EQ(listed[k]["reason"].get<std::string>(), pb.crossfield.surfaces[failed[k]].failure);
  }
  // A mesh that is not an oriented manifold (an edge used twice the same way) is refused with
  // a reason, not solved on.
  medial::MedialObject mo;
  for (const Eigen::Vector3d& x : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0),
                                   Eigen::Vector3d(0, -1, 0.5)}) {
    medial::MedialPoint p;
    p.position = x;
    mo.points.push_back(p);
  }
  medial::MedialSurface bad;
  bad.points = {0, 1, 2, 3};
  bad.triangles = {{0, 1, 2}, {0, 1, 3}};
  mo.surfaces.push_back(bad);
  frames::FrameSet fs;
  fs.frame_of_point.assign(mo.points.size(), -1);
  const auto f = crossfield::compute_surface_cross_field(mo, MedialSurfaceId(0), fs);
  EXPECT_NE(f.failure.find("not an oriented manifold"), std::string::npos) << f.failure;
}

// The harmonic cross field of a disc's mid-surface has one zero of order 4 at the centre (the
// boundary data are r^4 e^{4i phi}'s), which the mesh splits into four close singularities:
// blocks around a tiny central one. The diffusion steps move the four out, keeping their count
// and their signs.
TEST(CrossField, DiffusionStepsSpreadTheDiscsSingularities) {
  const auto& run = fields_run("builtin:disc");
  const auto& mo = run.medial;
  // Mean distance from the disc's axis of the singular triangles, and their index sum.
  auto spread = [&](const crossfield::SurfaceCrossField& f, MedialSurfaceId sid, int& sum, int& count) {
    const auto& s = mo.surfaces[sid.index()];
    double total = 0;
    sum = count = 0;
    for (size_t t = 0; t < s.triangles.size(); ++t) {
      if (f.index[t] == 0) continue;
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) c += mo.points[s.points[s.triangles[t][k]]].position / 3;
      total += std::hypot(c.x(), c.y());
      sum += f.index[t];
      ++count;
    }
    return count > 0 ? total / count : 0.0;
  };
  int mid = -1;
  for (size_t s = 0; s < run.crossfield.surfaces.size(); ++s) {
    int sum = 0, count = 0;
    spread(run.crossfield.surfaces[s], MedialSurfaceId(static_cast<int>(s)), sum, count);
    if (count == 4) mid = static_cast<int>(s);
  }
  ASSERT_GE(mid, 0) << "no surface with four singular triangles";
  crossfield::CrossFieldParams harmonic;
  harmonic.diffusion_steps = 0;
  const auto h = crossfield::compute_surface_cross_field(mo, MedialSurfaceId(mid), run.frames, harmonic);
  int sum_d = 0, count_d = 0, sum_h = 0, count_h = 0;
  const double r_d = spread(run.crossfield.surfaces[mid], MedialSurfaceId(mid), sum_d, count_d);
  const double r_h = spread(h, MedialSurfaceId(mid), sum_h, count_h);
  EXPECT_EQ(count_h, 4);
  EXPECT_EQ(sum_h, sum_d);
  EXPECT_EQ(sum_d, 4);  // four +1/4 points: Poincaré–Hopf on a disc aligned to its rim
  const double radius = 0.5 * run.boundary.bbox.sizes().x();
  EXPECT_LT(r_h, 0.15 * radius);
  EXPECT_GT(r_d, 2 * r_h);
}
