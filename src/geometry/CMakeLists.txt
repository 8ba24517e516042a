add_library(mhx_geometry STATIC load.cpp step_read.cpp boundary_model.cpp exact_geometry.cpp face_classifier.cpp builtin_models.cpp ruled_faces.cpp
  canonical.cpp canonical_fit.cpp)
target_link_libraries(mhx_geometry PUBLIC mhx_core)
target_include_directories(mhx_geometry SYSTEM PRIVATE ${OpenCASCADE_INCLUDE_DIR})
target_link_libraries(mhx_geometry PRIVATE TKernel TKMath TKBRep TKTopAlgo TKPrim TKBO TKBool TKGeomBase TKGeomAlgo
  TKG3d TKG2d TKShHealing TKMesh TKSTEP TKSTEPBase TKSTEPAttr TKSTEP209 TKIGES TKXSBase)
