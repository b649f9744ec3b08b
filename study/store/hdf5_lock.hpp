// The HDF5 library here is not built thread-safe: every HDF5 call of Talus holds this mutex.
#pragma once
#include <mutex>

namespace talus {

std::recursive_mutex& hdf5_mutex();

}  // namespace talus
