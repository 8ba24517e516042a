add_library(mhx_partition STATIC partition.cpp)
target_link_libraries(mhx_partition PUBLIC mhx_core mhx_geometry mhx_medial mhx_network Eigen3::Eigen)
