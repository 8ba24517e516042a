add_executable(test_frames test_sh_frame.cpp)
target_link_libraries(test_frames PRIVATE mhx_frames GTest::gtest_main)
gtest_discover_tests(test_frames)
