# Tests mirror src/: tests/<module>/ holds each module's tests. Three CTest labels:
#   unit   one binary per module, linking only that module (test_<module>);
#   model  the built-in models through the pipeline (test_models, with the every-model
#          invariants instantiated on the built-in models, test_cli, and test_fuzz: the CLI on
#          mutated STEP files);
#   hexme  the HexMe STEP models through the pipeline (test_hexme, the same invariants on them).
# Each binary runs as few processes as CTest needs to use both cores, so that every model's
# pipeline result is computed once per process (tests/support/pipeline_cache.h).
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
set(MODELS_DIR "${PROJECT_SOURCE_DIR}/models")

# Under MEDIALHEX_SANITIZE every test runs with the suppression files of tests/sanitize/ (only
# reports from inside third-party libraries) and prints UBSan's stack with each report; the
# timeout doubles, as model.pipeline alone takes 10 to 25 minutes there on 2 busy cores.
set(TEST_TIMEOUT 1800)
if(MEDIALHEX_SANITIZE)
  set(TEST_TIMEOUT 3600)
  set(SANITIZE_DIR "${PROJECT_SOURCE_DIR}/tests/sanitize")
  set(SANITIZE_ENV
      "ASAN_OPTIONS=check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1"
      "LSAN_OPTIONS=suppressions=${SANITIZE_DIR}/lsan.supp:print_suppressions=0"
      "UBSAN_OPTIONS=print_stacktrace=1:suppressions=${SANITIZE_DIR}/ubsan.supp")
endif()

# One CTest test running `target` (with gtest arguments ARGN), labelled `label`; COST orders
# the longest first so that two cores finish together.
function(mhx_test name target label cost)
  add_test(NAME ${name} COMMAND ${target} --gtest_brief=1 ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT ${TEST_TIMEOUT} COST ${cost} ENVIRONMENT "${SANITIZE_ENV}")
endfunction()

function(mhx_unit_test module)
  add_executable(test_${module} ${ARGN})
  target_link_libraries(test_${module} PRIVATE mhx_${module} GTest::gtest_main)
  target_include_directories(test_${module} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(test_${module} PRIVATE MEDIALHEX_MODELS_DIR="${MODELS_DIR}")
  mhx_test(unit.${module} test_${module} unit 1)
endfunction()

mhx_unit_test(core core/parallel_test.cpp)
mhx_unit_test(frames frames/sh_frame_test.cpp)
mhx_unit_test(geometry geometry/geometry_test.cpp geometry/canonical_test.cpp)
# canonical_test builds its solids with OpenCASCADE, as the geometry module does.
target_include_directories(test_geometry SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(test_geometry PRIVATE TKernel TKMath TKBRep TKTopAlgo TKPrim TKBO TKBool TKFillet TKGeomBase
                      TKGeomAlgo TKG3d TKG2d TKShHealing)
mhx_unit_test(medial medial/point_grid_test.cpp medial/triangulate_2d_test.cpp)
mhx_unit_test(crossfield crossfield/cross_field_test.cpp)
mhx_unit_test(network network/frame_turning_test.cpp)
mhx_unit_test(partition partition/crossings_test.cpp)
mhx_unit_test(hexmesh hexmesh/quality_test.cpp hexmesh/sweep_test.cpp)

file(GLOB INVARIANT_TESTS CONFIGURE_DEPENDS */*_invariants_test.cpp)
file(GLOB BUILTIN_TESTS CONFIGURE_DEPENDS */*_builtin_test.cpp)
file(GLOB HEXME_TESTS CONFIGURE_DEPENDS */*_hexme_test.cpp)
set(SUPPORT support/model_set.cpp support/pipeline_cache.cpp)

function(mhx_pipeline_test target)
  add_executable(${target} ${SUPPORT} ${INVARIANT_TESTS} ${ARGN})
  target_link_libraries(${target} PRIVATE mhx_app ${GMSH_LIBRARY} GTest::gtest_main)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support ${PROJECT_SOURCE_DIR}/tests/network)
  target_include_directories(${target} SYSTEM PRIVATE ${GMSH_INCLUDE_DIR})
  target_compile_definitions(${target} PRIVATE MEDIALHEX_MODELS_DIR="${MODELS_DIR}")
endfunction()

mhx_pipeline_test(test_models ${BUILTIN_TESTS} network/network_motion_test.cpp partition/partition_seeds_test.cpp)
mhx_test(model.pipeline test_models model 100 --gtest_filter=-*NetworkRobustness.*:*PartitionSeeds.*:*MeshSeeds.*:*Invariance*)
mhx_test(model.motion test_models model 50 --gtest_filter=*NetworkRobustness.*)
mhx_test(model.seeds test_models model 50 --gtest_filter=*PartitionSeeds.*:*MeshSeeds.*)
mhx_test(model.invariance test_models model 60 --gtest_filter=*Invariance*)

mhx_pipeline_test(test_hexme ${HEXME_TESTS})
target_compile_definitions(test_hexme PRIVATE MEDIALHEX_HEXME_SET)
mhx_test(hexme.pipeline test_hexme hexme 100)

add_executable(test_cli app/cli_test.cpp)
target_link_libraries(test_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE MEDIALHEX_MODELS_DIR="${MODELS_DIR}" MEDIALHEX_BINARY="$<TARGET_FILE:medialhex>")
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
add_dependencies(test_cli medialhex)
mhx_test(model.cli test_cli model 20)

# The mesh files read back by meshio, with Debian's interpreter (python3-meshio is installed for it).
find_program(SYSTEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME model.formats COMMAND ${SYSTEM_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/app/formats_read_back.py
         $<TARGET_FILE:medialhex>)
set_tests_properties(model.formats PROPERTIES LABELS model COST 5 ENVIRONMENT "${SANITIZE_ENV}")

# medialhex on seeded mutations of STEP files: clean failure or success, never a crash or a hang.
add_executable(test_fuzz app/fuzz_test.cpp)
target_link_libraries(test_fuzz PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_fuzz PRIVATE MEDIALHEX_MODELS_DIR="${MODELS_DIR}"
                           MEDIALHEX_BINARY="$<TARGET_FILE:medialhex>")
target_include_directories(test_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
add_dependencies(test_fuzz medialhex)
mhx_test(model.fuzz test_fuzz model 30)

# No function in src/ over 150 lines, no source file over 800 (docs/architecture.md).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME unit.code_size COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/function-lengths.py
         ${PROJECT_SOURCE_DIR}/src)
set_tests_properties(unit.code_size PROPERTIES LABELS unit COST 1)
