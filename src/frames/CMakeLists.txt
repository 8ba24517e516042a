add_library(mhx_frames STATIC sh_frame.cpp medial_frames.cpp)
target_link_libraries(mhx_frames PUBLIC mhx_core mhx_geometry mhx_medial Eigen3::Eigen)
