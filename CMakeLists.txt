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

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenCASCADE REQUIRED)
find_package(CGAL REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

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
