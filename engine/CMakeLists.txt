add_library(talus_engine STATIC
  params.cpp particles.cpp pair_list.cpp stepper.cpp step_profile.cpp column.cpp
  simulation.cpp stop_rule.cpp stability_guard.cpp checkpoint.cpp bench.cpp grain_stress.cpp)
target_include_directories(talus_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(talus_engine PUBLIC OpenMP::OpenMP_CXX)
# The kernel is the hot path: let the compiler use this CPU's vector units (AVX2/AVX-512),
# but never contract a*b+c into FMA (see -ffp-contract=off at the top): the results stay
# bitwise the same whatever the vector width.
# -fno-math-errno: sqrt need not set errno, so it compiles to one instruction with no NaN
# branch (the results do not change).
# -fno-trapping-math: the pair law computes every case and selects (engine/contact_law.hpp); with
# trapping math GCC may not compute a case's multiply where the select would not use it, and without
# AVX-512's masked arithmetic it then leaves the whole loop scalar (AVX2 machines ran 3.5x slower).
# It changes which floating-point exception flags may be raised, never a value: the results are the
# same bits (PairLaw.* in tests/engine/staging compares the vectorised law with the one-pair-at-a-time
# law under these flags; h5diff of a run against a build without it: docs/notes/performance-log.md).
set(TALUS_KERNEL_FLAGS -fno-math-errno -fno-trapping-math CACHE INTERNAL "the kernel's floating-point flags")
target_compile_options(talus_engine PRIVATE -march=native ${TALUS_KERNEL_FLAGS})
