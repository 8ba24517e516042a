add_library(mhx_core INTERFACE)
target_include_directories(mhx_core INTERFACE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(mhx_core INTERFACE Eigen3::Eigen)
