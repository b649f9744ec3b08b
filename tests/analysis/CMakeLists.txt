# test_analysis: hand-made configurations with known answers, and the recorder on small engine runs.
file(GLOB TALUS_ANALYSIS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_analysis ${TALUS_ANALYSIS_TESTS})
target_link_libraries(test_analysis PRIVATE talus_analysis GTest::gtest_main)
gtest_discover_tests(test_analysis DISCOVERY_TIMEOUT 60)

# Optional micro-benchmark of a cluster pass on 10 000 particles (Google Benchmark).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_analysis_clusters bench/bench_clusters.cpp)
  target_link_libraries(bench_analysis_clusters PRIVATE talus_analysis benchmark::benchmark)
endif()
