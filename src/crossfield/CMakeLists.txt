add_library(mhx_crossfield STATIC cross_field.cpp)
target_link_libraries(mhx_crossfield PUBLIC mhx_core mhx_frames mhx_medial Eigen3::Eigen)
