# test_analysis: hand-made configurations with known answers, and the recorder on small engine runs.
file(GLOB TALUS_ANALYSIS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_analysis ${TALUS_ANALYSIS_TESTS})
target_link_libraries(test_analysis PRIVATE talus_analysis GTest::gtest_main)
gtest_discover_tests(test_analysis DISCOVERY_TIMEOUT 60)
