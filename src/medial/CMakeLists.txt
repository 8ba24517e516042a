add_library(mhx_medial STATIC medial.cpp sampling.cpp refine.cpp validate.cpp voronoi.cpp sheet_mesh.cpp footprint.cpp sheet_clean.cpp triangulate_2d.cpp)
target_link_libraries(mhx_medial PUBLIC mhx_core mhx_geometry PRIVATE CGAL::CGAL)
