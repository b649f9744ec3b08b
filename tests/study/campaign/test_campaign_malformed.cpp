// Every file in tests/study/campaign/malformed/ is a bad campaign whose first line says what the error must be:
//   # expect: <line> <key> <substring of the message>      (line 0: not tied to a line; key '-': none)
// One parametrised test loads each and checks that InputError names that line and key and says that.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "study/campaign/campaign_file.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kMalformed = fs::path(TALUS_SOURCE_DIR) / "tests" / "study" / "campaign" / "malformed";

struct Expectation {
  bool ok = false;
  int line = -1;
  std::string key, substring;
};

Expectation read_expectation(const fs::path& file) {
  std::ifstream in(file);
  std::string first;
  std::getline(in, first);
  Expectation e;
  const std::string tag = "# expect: ";
  if (first.rfind(tag, 0) != 0) return e;
  std::istringstream s(first.substr(tag.size()));
  if (!(s >> e.line >> e.key)) return e;
  std::getline(s >> std::ws, e.substring);
  if (e.key == "-") e.key.clear();
  e.ok = !e.substring.empty();
  return e;
}

std::vector<std::string> malformed_files() {
  std::vector<std::string> names;
  if (fs::is_directory(kMalformed))
    for (const auto& f : fs::directory_iterator(kMalformed))
      if (f.path().extension() == ".yaml") names.push_back(f.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

class Malformed : public ::testing::TestWithParam<std::string> {};

TEST_P(Malformed, FailsWithLineKeyAndMessage) {
  const fs::path file = kMalformed / (GetParam() + ".yaml");
  const Expectation want = read_expectation(file);
  ASSERT_TRUE(want.ok) << file << ": the first line must be '# expect: <line> <key> <substring>'";
  try {
    const talus::CampaignSpec spec = talus::load_campaign(file.string());
    FAIL() << file << " was accepted (" << spec.runs.size() << " runs); expected an error at line " << want.line
           << ", key '" << want.key << "': " << want.substring;
  } catch (const talus::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file, file.string()) << what;
    EXPECT_EQ(e.line, want.line) << what;
    EXPECT_EQ(e.key, want.key) << what;
    EXPECT_NE(e.message.find(want.substring), std::string::npos)
        << "message does not contain \"" << want.substring << "\":\n  " << what;
    // what() starts with file:line: and names the key, as a compiler error does
    const std::string head = file.string() + (want.line > 0 ? ":" + std::to_string(want.line) : "") + ": ";
    EXPECT_EQ(what.rfind(head, 0), 0u) << what;
    if (!want.key.empty()) {
      EXPECT_NE(what.find("key '" + want.key + "'"), std::string::npos) << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Files, Malformed, ::testing::ValuesIn(malformed_files()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(MalformedFiles, AtLeastThirtyAreChecked) { EXPECT_GE(malformed_files().size(), 30u); }

TEST(MalformedFiles, StoresPointUnderMalformedStore) {
  // For the CLI test (exit code 2, store unchanged): a file's store, when it names one, lives under
  // malformed-store/ relative to the working directory, except the file that tests a missing directory.
  for (const auto& name : malformed_files()) {
    std::ifstream in(kMalformed / (name + ".yaml"));
    for (std::string l; std::getline(in, l);)
      if (l.rfind("store:", 0) == 0 && name != "store_directory_missing") {
        EXPECT_NE(l.find("malformed-store/"), std::string::npos) << name << ": " << l;
      }
  }
}

TEST(LoadCampaign, MissingFileIsAnInputError) {
  try {
    talus::load_campaign("no/such/campaign.yaml");
    FAIL() << "accepted a missing file";
  } catch (const talus::InputError& e) {
    EXPECT_EQ(e.file, "no/such/campaign.yaml");
    EXPECT_EQ(e.line, 0);
    EXPECT_NE(e.message.find("does not exist"), std::string::npos) << e.what();
  }
}

TEST(LoadCampaign, DirectoryIsAnInputError) {
  EXPECT_THROW(talus::load_campaign(kMalformed.string()), talus::InputError);
}

TEST(LoadCampaign, EmptyTextIsAnInputError) {
  try {
    talus::parse_campaign("", "empty.yaml");
    FAIL();
  } catch (const talus::InputError& e) {
    EXPECT_NE(e.message.find("empty"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("empty.yaml: ", 0), 0u) << e.what();
  }
}

}  // namespace
