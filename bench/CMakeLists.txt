find_package(benchmark REQUIRED)
add_executable(bench_medial bench_medial.cpp)
target_link_libraries(bench_medial PRIVATE mhx_app benchmark::benchmark)
target_compile_definitions(bench_medial PRIVATE MEDIALHEX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
