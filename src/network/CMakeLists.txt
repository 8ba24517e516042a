add_library(mhx_network STATIC singularities.cpp lookup.cpp surface_mesh.cpp streamlines.cpp)
target_link_libraries(mhx_network PUBLIC mhx_core mhx_crossfield mhx_geometry mhx_medial Eigen3::Eigen)
