add_library(mhx_frames STATIC sh_frame.cpp)
target_link_libraries(mhx_frames PUBLIC mhx_core Eigen3::Eigen)
