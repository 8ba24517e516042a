// Stage 2 on HexMe models: the cube's six-face centre, and the degenerate medial objects reported as such.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include "core/error.h"
#include "geometry/geometry.h"
#include "medial/validate.h"
#include "pipeline_cache.h"
#include "test_support.h"
#include "medial_checks.h"

using namespace mhx;
using namespace mhx::medial;
using mhx::test::medial_run;
using mhx::test::faces_of;

TEST(MedialTopology, CubeCentreIsOneVertexTouchingSixFaces) {
  const auto& mo = medial_run(test::model_path("hexme/s01o_cube.step")).medial;
  ASSERT_EQ(mo.vertices.size(), 1u);
  EXPECT_EQ(faces_of(mo, mo.vertices[0].generators).size(), 6u);
  EXPECT_EQ(mo.surfaces.size(), 12u);
  EXPECT_EQ(mo.edges.size(), 8u);
}

class HexMeDegenerate : public ::testing::TestWithParam<std::string> {};
TEST_P(HexMeDegenerate, IsReportedAsDegenerate) {
  try {
    app::run_medial(GetParam(), {}, {});
    FAIL() << "no error";
  } catch (const StageError& e) {
    EXPECT_EQ(e.stage, "medial");
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos) << e.what();
  }
}
INSTANTIATE_TEST_SUITE_P(Medial, HexMeDegenerate, ::testing::ValuesIn(test::hexme_degenerate()),
                         [](const auto& info) { return test::model_name(info.param); });
