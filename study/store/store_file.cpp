#include "study/store/store.hpp"

#include "study/store/hdf5_io.hpp"
#include "study/store/seal.hpp"
#include "study/store/store_groups.hpp"

namespace talus {

using namespace h5io;

namespace {
// The seal of a store, checked before HDF5 reads it: a damaged store is refused with a message.
void check_store_seal(const std::string& store_path) {
  const SealCheck seal = check_seal(store_path);
  if (seal.state == SealState::Damaged) throw DamagedFile(store_path + " is damaged: " + seal.why);
}
}  // namespace

std::optional<std::pair<std::string, std::string>> read_store_identity(const std::string& store_path) {
  if (!file_exists(store_path)) return std::nullopt;
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5::Exception::dontPrint();
  check_store_seal(store_path);
  try {
    H5::H5File f(store_path, H5F_ACC_RDONLY);
    if (!f.attrExists("name") || !f.attrExists("campaign_hash"))
      throw StoreError(store_path + " is an HDF5 file but not a Talus store (no 'name' attribute)");
    return std::make_pair(get_str(f, "name"), get_str(f, "campaign_hash"));
  } catch (const H5::Exception& e) {
    throw StoreError(store_path + " is not a Talus store (" + h5_message(e) + ")");
  }
}

StoreSummary read_store_summary(const std::string& store_path) {
  if (!file_exists(store_path)) throw StoreError(store_path + ": no such store");
  std::lock_guard<std::recursive_mutex> lock(hdf5_mutex());
  H5::Exception::dontPrint();
  check_store_seal(store_path);
  try {
    H5::H5File f(store_path, H5F_ACC_RDONLY);
    StoreSummary s;
    if (!f.attrExists("name")) throw StoreError(store_path + " is not a Talus store (no 'name' attribute)");
    s.name = get_str(f, "name");
    s.campaign_hash = get_str(f, "campaign_hash");
    s.format_version = static_cast<int>(get_i64(f, "format_version"));
    if (s.format_version > kStoreFormatVersion)
      throw StoreError(store_path + ": format_version " + std::to_string(s.format_version) +
                       " is newer than this talus (" + std::to_string(kStoreFormatVersion) + ")");
    s.campaign_text = get_text(f, "campaign_text");
    s.rows = read_summary_group(f.openGroup("summary"));
    s.fits = read_fits(f.openGroup("fits"));
    return s;
  } catch (const H5::Exception& e) {
    throw StoreError(store_path + " is not a readable Talus store (" + h5_message(e) + ")");
  }
}

}  // namespace talus
