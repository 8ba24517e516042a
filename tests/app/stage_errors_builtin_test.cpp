// The stage boundary: a library's exception inside a stage becomes StageError of that stage
// (exit 4), whatever its type; InputError and StageError pass as they are.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "app/pipeline.h"

using namespace mhx;

TEST(StageBoundary, LibraryExceptionsBecomeStageErrors) {
  auto stage_error_of = [](auto thrower) -> std::string {
    try {
      app::in_stage("medial", thrower);
    } catch (const StageError& e) {
      EXPECT_EQ(e.stage, "medial");
      return e.what();
    } catch (...) {
      ADD_FAILURE() << "not a StageError";
    }
    return {};
  };
  // CGAL's failed checks are std::logic_error; Gmsh may throw strings; anything else goes too.
  EXPECT_EQ(stage_error_of([] { throw std::logic_error("CGAL ERROR: precondition violation"); }),
            "medial: CGAL ERROR: precondition violation");
  EXPECT_EQ(stage_error_of([] { throw std::string("Gmsh: unknown entity"); }), "medial: Gmsh: unknown entity");
  EXPECT_EQ(stage_error_of([] { throw std::bad_alloc(); }), "medial: out of memory");
  EXPECT_NE(stage_error_of([] { throw 42; }).find("unknown kind"), std::string::npos);
  EXPECT_THROW(app::in_stage("medial", [] { throw InputError("bad file"); }), InputError);
  try {
    app::in_stage("medial", [] { throw StageError("network", "open"); });
  } catch (const StageError& e) {
    EXPECT_EQ(e.stage, "network");
  }
  EXPECT_EQ(app::in_stage("medial", [] { return 7; }), 7);
}
