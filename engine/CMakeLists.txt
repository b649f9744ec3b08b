add_library(talus_engine STATIC
  params.cpp particles.cpp pair_list.cpp forces.cpp integrator.cpp column.cpp
  simulation.cpp stability_guard.cpp checkpoint.cpp bench.cpp)
target_include_directories(talus_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(talus_engine PUBLIC OpenMP::OpenMP_CXX)
# The kernel is the hot path: let the compiler use this CPU's vector units (AVX2/AVX-512),
# but never contract a*b+c into FMA (see -ffp-contract=off at the top): the results stay
# bitwise the same whatever the vector width.
# -fno-math-errno: sqrt need not set errno, so it compiles to one instruction with no NaN
# branch (the results do not change).
target_compile_options(talus_engine PRIVATE -march=native -fno-math-errno)
