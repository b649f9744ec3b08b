# bench/: measuring tools built with the project (into build/bench/), so that a change of the engine's or
# the study's interface breaks them in the normal build rather than when someone next needs one.
# Each tool's header says what it measures and how to run it; bench/README.md lists them.

# Tools on the engine alone.
foreach(tool overlap_edge roofline)
  add_executable(${tool} ${tool}.cpp)
  target_link_libraries(${tool} PRIVATE talus_engine)
endforeach()

# Tools that read campaigns, checkpoints and settled columns as `talus` does.
foreach(tool check_campaign inspect_checkpoint follow_grain snapshot_cost export_scene front_compare rebuild_time
             profile_bench)
  add_executable(${tool} ${tool}.cpp)
  target_link_libraries(${tool} PRIVATE talus_study)
endforeach()

# The cost of a contact and a bond cluster pass on 10 000 particles, side by side (Google Benchmark; built
# when it is installed).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(cluster_pass cluster_pass.cpp)
  target_link_libraries(cluster_pass PRIVATE talus_analysis benchmark::benchmark)
endif()

# The summary of a store of 300 runs read from the store, beside the same rows read from the run files.
add_executable(summary_read summary_read.cpp)
target_link_libraries(summary_read PRIVATE talus_store)
target_include_directories(summary_read PRIVATE ${PROJECT_SOURCE_DIR}/tests/helpers)

# What a libgomp barrier and fork/join cost on this machine (no Talus code).
add_executable(omp_sync_cost omp_sync_cost.cpp)
target_link_libraries(omp_sync_cost PRIVATE OpenMP::OpenMP_CXX)

# The roofline compiles the engine's staged pair law itself (engine/pair_staging.hpp is header code), so it
# takes the kernel's flags: the same vector width and arithmetic as the step it bounds.
target_compile_options(roofline PRIVATE -march=native ${TALUS_KERNEL_FLAGS})
