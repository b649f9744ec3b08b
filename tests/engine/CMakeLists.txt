file(GLOB ENGINE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_engine ${ENGINE_TEST_SOURCES})
target_link_libraries(test_engine PRIVATE talus_engine GTest::gtest_main)
gtest_discover_tests(test_engine DISCOVERY_TIMEOUT 60 PROPERTIES LABELS engine
  # ctest runs tests side by side: passive waiting keeps idle OpenMP threads off the cores
  ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
