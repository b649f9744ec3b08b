file(GLOB ENGINE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(test_engine ${ENGINE_TEST_SOURCES})
target_link_libraries(test_engine PRIVATE talus_engine GTest::gtest_main)
gtest_discover_tests(test_engine DISCOVERY_TIMEOUT 60 PROPERTIES LABELS engine
  # ctest runs tests side by side: passive waiting keeps idle OpenMP threads off the cores
  ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")

# The pair staging's three compiled paths, each in its own binary (the path is chosen by the
# compiler's target flags, so one binary can hold only one of them), with the kernel's floating-point
# flags so that the pair law vectorises there as in the engine. The staging is header-only: the binaries
# do not link the engine. x86 only (the flags name x86 vector units).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  # a build made without some vector unit on purpose (-DCMAKE_CXX_FLAGS=-mno-avx512f) cannot compile that path
  set(narrowed 0)
  if(CMAKE_CXX_FLAGS MATCHES "-mno-avx")
    set(narrowed 1)
  endif()
  foreach(path avx512 avx scalar)
    add_executable(test_staging_${path} staging/test_pair_staging.cpp)
    target_include_directories(test_staging_${path} PRIVATE ${PROJECT_SOURCE_DIR})
    target_link_libraries(test_staging_${path} PRIVATE GTest::gtest_main)
    target_compile_definitions(test_staging_${path} PRIVATE TALUS_STAGING_PATH="${path}"
                               TALUS_STAGING_FLAGS_NARROWED=${narrowed})
    target_compile_options(test_staging_${path} PRIVATE ${TALUS_KERNEL_FLAGS})
    gtest_discover_tests(test_staging_${path} TEST_SUFFIX .${path} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS engine)
  endforeach()
  target_compile_options(test_staging_avx512 PRIVATE -march=native)
  target_compile_options(test_staging_avx PRIVATE -march=native -mno-avx512f)
  target_compile_options(test_staging_scalar PRIVATE -mno-avx)
endif()
