# study/: campaigns (YAML), the job queue, the HDF5 store and the `talus` command line, as seven
# libraries, each linking only to the ones below it (README.md of each folder; tests/study/include_rule.py
# checks the includes):
#   common < campaign < store < run < queue < cluster < cli
# Every header is included from the project root ("study/store/lock.hpp"). Each folder's library is every
# *.cpp of it (CONFIGURE_DEPENDS: a new file is picked up by the next build).
function(talus_study_library name)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  list(REMOVE_ITEM _sources ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cpp)
  add_library(talus_${name} STATIC ${_sources})
  target_include_directories(talus_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(talus_${name} PUBLIC ${ARGN})
endfunction()

find_package(Threads REQUIRED)
talus_study_library(common Threads::Threads)
talus_study_library(campaign talus_common talus_engine talus_analysis yaml-cpp xxhash)
talus_study_library(store talus_campaign hdf5::hdf5_cpp hdf5::hdf5)
talus_study_library(run talus_store)
talus_study_library(queue talus_run)
talus_study_library(cluster talus_queue)
talus_study_library(cli talus_cluster CLI11::CLI11)

# Everything of study/ at once, for the tests and the bench tools.
add_library(talus_study INTERFACE)
target_link_libraries(talus_study INTERFACE talus_cli)

# Provenance of the build (study/store/provenance.cpp writes it into every store and run file, `talus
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
# Only provenance.cpp reads the generated header.
target_include_directories(talus_store PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_dependencies(talus_store talus_build_info)

# The executable: build/study/talus.
add_executable(talus cli/main.cpp)
target_link_libraries(talus PRIVATE talus_cli)
