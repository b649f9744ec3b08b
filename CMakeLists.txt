cmake_minimum_required(VERSION 3.20)
project(talus VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the kernel's speed is part of the product.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Determinism: no -ffast-math, no FMA contraction, so that results are bitwise the same
# for every thread count and between the vectorised and scalar paths of a loop.
add_compile_options(-Wall -Wextra -ffp-contract=off)
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED CONFIG)
find_package(GTest REQUIRED)

add_subdirectory(engine)
add_subdirectory(analysis)
add_subdirectory(study)
add_subdirectory(bench)   # the measuring tools (bench/README.md)

enable_testing()
add_subdirectory(tests)
