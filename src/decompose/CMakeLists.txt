add_library(mhx_decompose STATIC decompose.cpp block_topology.cpp hole_cuts.cpp axis_cuts.cpp corner_cuts.cpp)
target_link_libraries(mhx_decompose PUBLIC mhx_core mhx_geometry)
target_include_directories(mhx_decompose SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(mhx_decompose PRIVATE TKernel TKMath TKBRep TKTopAlgo TKBO TKGeomBase TKGeomAlgo TKG3d TKG2d
  TKShHealing TKMesh TKSTEP TKSTEPBase TKXSBase)
