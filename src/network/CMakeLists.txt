add_library(mhx_network STATIC singularities.cpp lookup.cpp surface_mesh.cpp streamlines.cpp
  tracer.cpp tracer_seeds.cpp tracer_trace.cpp tracer_joins.cpp tracer_seams.cpp tracer_ends.cpp tracer_smooth.cpp)
target_link_libraries(mhx_network PUBLIC mhx_core mhx_crossfield mhx_geometry mhx_medial Eigen3::Eigen)
