# study/: campaigns (YAML), the job queue, the HDF5 store and the `talus` command line.
# The library is every study/*.cpp but main.cpp (CONFIGURE_DEPENDS: a new file is picked up by the next build).
file(GLOB TALUS_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM TALUS_STUDY_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(talus_study STATIC ${TALUS_STUDY_SOURCES})
target_include_directories(talus_study PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
find_package(Threads REQUIRED)
target_link_libraries(talus_study PUBLIC
  talus_engine talus_analysis yaml-cpp hdf5::hdf5_cpp hdf5::hdf5 CLI11::CLI11 xxhash Threads::Threads)

# Provenance of the build (study/provenance.cpp writes it into every store and run file, `talus
# --version` prints it): git describe at build time, the compiler and the flags of the kernel.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _talus_bt)
set(_talus_flags "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_talus_bt}} -Wall -Wextra -ffp-contract=off -march=native ${TALUS_KERNEL_FLAGS}")
string(REPLACE ";" " " _talus_flags "${_talus_flags}")
string(STRIP "${_talus_flags}" _talus_flags)
add_custom_target(talus_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.hpp
          -DVERSION=${PROJECT_VERSION} "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          "-DFLAGS=${_talus_flags}" -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -P ${PROJECT_SOURCE_DIR}/cmake/talus_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/build_info.hpp
  COMMENT "talus: build provenance (git describe)")
add_dependencies(talus_study talus_build_info)

# The executable: build/study/talus.
add_executable(talus main.cpp)
target_link_libraries(talus PRIVATE talus_study)
