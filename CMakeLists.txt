cmake_minimum_required(VERSION 3.20)
project(medialhex VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MEDIALHEX_TESTS "Build the tests" ON)
option(MEDIALHEX_BENCH "Build the benchmarks" OFF)
option(MEDIALHEX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (make sanitize)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCASCADE REQUIRED)
find_package(CGAL REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# Sanitized build: any undefined behaviour aborts (no recovery), so that a report fails its test.
# -O1 and frame pointers keep the stack traces exact at a bearable speed; _GLIBCXX_ASSERTIONS checks
# std indexing that stays inside a container's capacity, which ASan cannot see. No float sanitizers:
# CGAL's interval arithmetic divides by zero and overflows on purpose.
if(MEDIALHEX_SANITIZE)
  set(MHX_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_compile_options(${MHX_SANITIZE_FLAGS} -O1 -g -D_GLIBCXX_ASSERTIONS)
  add_link_options(${MHX_SANITIZE_FLAGS})
endif()

# One library per pipeline stage (docs/architecture.md). OpenCASCADE only in geometry, decompose
# and hexmesh; CGAL only in medial (voronoi.cpp, triangulate_2d.cpp); Gmsh only in hexmesh.
add_subdirectory(src/core)
add_subdirectory(src/geometry)
add_subdirectory(src/medial)
add_subdirectory(src/frames)
add_subdirectory(src/crossfield)
add_subdirectory(src/network)
add_subdirectory(src/partition)
add_subdirectory(src/decompose)
add_subdirectory(src/hexmesh)
add_subdirectory(src/io)
add_subdirectory(src/app)

if(MEDIALHEX_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MEDIALHEX_BENCH)
  add_subdirectory(bench)
endif()
