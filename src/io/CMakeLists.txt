add_library(mhx_io STATIC vtu.cpp output_dir.cpp medial_io.cpp fields_io.cpp network_io.cpp hex_io.cpp)
target_link_libraries(mhx_io PUBLIC mhx_core mhx_geometry mhx_medial mhx_frames mhx_crossfield mhx_network mhx_partition mhx_decompose mhx_hexmesh nlohmann_json::nlohmann_json)
