# The unit tests of study/, one binary a folder of it (tests/study/<folder>/*.cpp: test_study_<folder>), and
# the one-way rule of its includes (include_rule.py). The tests that run the `talus` binary are tests/cli/.
foreach(folder common campaign store run queue)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  add_executable(test_study_${folder} ${_sources})
  target_link_libraries(test_study_${folder} PRIVATE talus_${folder} yaml-cpp GTest::gtest_main)
  target_include_directories(test_study_${folder} PRIVATE ${PROJECT_SOURCE_DIR}/tests/helpers)
  # Tests find tests/study/campaign/malformed/ and campaigns/ through the source tree.
  target_compile_definitions(test_study_${folder} PRIVATE TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Run from the build dir; tests that need files make their own under it.
  gtest_discover_tests(test_study_${folder} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
endforeach()

find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME study_include_rule COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/include_rule.py ${PROJECT_SOURCE_DIR})
# Only cli/ writes to stdout and stderr (output_rule.py).
add_test(NAME study_output_rule COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/output_rule.py ${PROJECT_SOURCE_DIR})
