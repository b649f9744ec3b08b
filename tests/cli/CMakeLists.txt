# test_cli: the tests that run the real `talus` binary (its path comes from here, and it is built before
# the tests): the commands, the store's safety (damage, integrity, a full disk, locks), resume after a kill,
# SLURM with a fake sbatch, limits and failed runs.
file(GLOB TALUS_CLI_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_cli ${TALUS_CLI_TEST_SOURCES})
target_link_libraries(test_cli PRIVATE talus_study yaml-cpp GTest::gtest_main)
target_include_directories(test_cli PRIVATE ${PROJECT_SOURCE_DIR}/tests/helpers)
target_compile_definitions(test_cli PRIVATE TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TALUS_BIN="$<TARGET_FILE:talus>")
add_dependencies(test_cli talus)
# Run from the build dir; tests that need files make their own under it.
gtest_discover_tests(test_cli WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
