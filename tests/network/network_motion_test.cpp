// The line network does not hang on the last digits of the input: built-in models moved by tiny
// rigid motions keep their singularities, streamlines and closure.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <set>
#include <sstream>

#include "network_support.h"

using namespace mhx;

class NetworkRobustness : public ::testing::TestWithParam<std::string> {};

// The network must not hang on the last digits of the input. Moved rigidly by a tiny rotation
// and shift (every coordinate of the medial object changes in its last digits, and ties in the
// Delaunay step break another way), each model keeps its singularities (type and index), the
// streamlines of each, no dangling end, and its open border and crossings where they were 0.
// The long prisms' and the round boss's junction frames are singular or nearly so (such motions
// could make spurious Type-2 points there, were corner points kept); on the plate with a round
// boss, the 1e-5 turn puts a seam crossing's foot on a sliver, whose centroid would send the
// continuation the wrong way along the seam (the side is taken from the sheet's mesh around
// the foot).
TEST_P(NetworkRobustness, TinyRigidMotionsKeepTheNetwork) {
  namespace fs = std::filesystem;
  const fs::path dir = test::temp_path("moved_" + test::model_name(GetParam()));
  fs::create_directories(dir);
  struct Motion {
    Eigen::Vector3d axis;
    double angle;
    Eigen::Vector3d shift;
  };
  const std::vector<Motion> motions = {
      {{1, 2, 3}, 1e-9, {1e-9, -2e-9, 3e-9}}, {{-3, 1, 2}, 3e-8, {0, 0, 0}}, {{2, -1, 1}, 1e-5, {0.1, 0, 0}}};
  auto signature = [](const network::Singularities& s, const network::LineNetwork& net) {
    std::multiset<std::array<int, 3>> out;
    for (size_t l = 0; l < s.lines.size(); ++l)
      out.insert({static_cast<int>(s.lines[l].type), s.lines[l].index, static_cast<int>(net.roots[l].size())});
    return out;
  };
  int k = 0;
  {
    const std::string model = GetParam();
    const auto& base = test::network_case(model).run;
    for (const Motion& m : motions) {
      const fs::path path = dir / ("moved" + std::to_string(k++) + ".brep");
      geometry::write_brep(geometry::moved(geometry::load_solid(model), m.axis.normalized(), m.angle, m.shift), path);
      app::Options opt;
      opt.check_stride = 50;
      const auto run = app::run_network(path.string(), opt, {});
      std::ostringstream what;
      what << model << " turned by " << m.angle;
      EXPECT_EQ(signature(run.singularities, run.network), signature(base.singularities, base.network))
          << what.str();
      EXPECT_EQ(run.network.dangling, 0) << what.str();
      if (base.partition.open.length == 0) {
        EXPECT_EQ(run.partition.open.length, 0) << what.str();
      }
      if (base.partition.crossings.empty()) {
        EXPECT_TRUE(run.partition.crossings.empty()) << what.str();
      }
    }
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Models, NetworkRobustness,
                         ::testing::Values("builtin:long_prism", "builtin:long_prism:n=5", "builtin:disc_boss",
                                           "builtin:half_disc", "builtin:flip_prism", "builtin:plate_cyl_boss"),
                         [](const auto& info) { return test::model_name(info.param); });
