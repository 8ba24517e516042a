add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli PRIVATE MEDIALHEX_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  MEDIALHEX_BINARY="$<TARGET_FILE:medialhex>")
add_dependencies(test_cli medialhex)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
