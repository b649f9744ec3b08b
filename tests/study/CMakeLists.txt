# test_study: every tests/study/*.cpp (campaign parsing, grid, run ids; store, queue and CLI tests too).
file(GLOB TALUS_STUDY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_study ${TALUS_STUDY_TEST_SOURCES})
target_link_libraries(test_study PRIVATE talus_study yaml-cpp GTest::gtest_main)
# Tests find tests/study/malformed/ and campaigns/ through the source tree.
target_compile_definitions(test_study PRIVATE TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Run from the build dir; tests that need files make their own under it.
gtest_discover_tests(test_study WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
# Store, lock, CLI and resume tests (test_store*.cpp, test_cli*.cpp, test_resume*.cpp) run the real
# `talus` binary: its path comes from here, and it is built before the tests.
target_compile_definitions(test_study PRIVATE TALUS_BIN="$<TARGET_FILE:talus>")
add_dependencies(test_study talus)
