add_library(mhx_app STATIC pipeline.cpp stage7.cpp routes.cpp commands.cpp)
target_link_libraries(mhx_app PUBLIC mhx_core mhx_geometry mhx_medial mhx_frames mhx_crossfield mhx_network mhx_partition mhx_decompose mhx_hexmesh mhx_io nlohmann_json::nlohmann_json)
add_executable(medialhex main.cpp)
target_link_libraries(medialhex PRIVATE mhx_app CLI11::CLI11)
