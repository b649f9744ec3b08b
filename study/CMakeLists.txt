# study/: campaigns (YAML), the job queue, the HDF5 store and the `talus` command line.
# The library is every study/*.cpp but main.cpp (CONFIGURE_DEPENDS: a new file is picked up by the next build).
file(GLOB TALUS_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM TALUS_STUDY_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(talus_study STATIC ${TALUS_STUDY_SOURCES})
target_include_directories(talus_study PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(talus_study PUBLIC
  talus_engine talus_analysis yaml-cpp hdf5::hdf5_cpp hdf5::hdf5 CLI11::CLI11 xxhash Threads::Threads)

# The executable: build/study/talus.
add_executable(talus main.cpp)
target_link_libraries(talus PRIVATE talus_study)
