// shell_quote (study/common/text.hpp), the one quoting of every value `talus submit` puts in its job scripts:
// each byte 0-255, alone, between letters and all together, quoted and read back by bash, gives the
// same bytes, and the quoted word never holds a newline or a carriage return (so it cannot start a
// line of a script, in a command or in a comment).
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "study/common/text.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using talus::control_byte_in;
using talus::shell_quote;

namespace {

const talus_test::Scratch scratch("shell_quote");

// What bash makes of each quoted word: a script `printf '%s\0' WORD...` run by bash, its output split
// at the NULs.
std::vector<std::string> bash_reads(const std::vector<std::string>& words, const fs::path& dir) {
  std::string script = "printf '%s\\0'";
  for (const auto& w : words) {
    script += ' ';
    script += shell_quote(w);
  }
  script += "\n";
  std::ofstream(dir / "words.sh", std::ios::binary) << script;
  const std::string cmd = "LC_ALL=C bash " + (dir / "words.sh").string() + " > " + (dir / "words.out").string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << script;
  const std::string out = talus_test::slurp(dir / "words.out");
  std::vector<std::string> got;
  std::string cur;
  for (char c : out) {
    if (c == '\0') {
      got.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  return got;
}

}  // namespace

TEST(ShellQuote, EveryByteReadsBackAsItselfOnOneLine) {
  const fs::path d = scratch.fresh_dir("bytes");
  std::vector<std::string> words;
  std::string all;
  for (int b = 1; b < 256; ++b) {  // (a NUL cannot be in an argument or a path: bash ends a word there)
    const std::string c(1, static_cast<char>(b));
    words.push_back(c);
    words.push_back("a" + c + "b");
    words.push_back(c + c + "'" + c);
    all += c;
  }
  words.push_back(all);
  words.push_back("");
  words.push_back("'");
  words.push_back("$(touch PWNED)");
  words.push_back("`touch PWNED`");
  words.push_back("debug\ntouch PWNED #");
  words.push_back("a\\");
  words.push_back("\\x41");
  words.push_back("~root");
  words.push_back("a=b");
  for (const auto& w : words) {
    const std::string q = shell_quote(w);
    EXPECT_EQ(q.find_first_of("\n\r"), std::string::npos) << "quoted word spans lines: " << q;
  }
  const auto got = bash_reads(words, d);
  ASSERT_EQ(got.size(), words.size());
  for (std::size_t i = 0; i < words.size(); ++i) EXPECT_EQ(got[i], words[i]) << "quoted as " << shell_quote(words[i]);
  EXPECT_FALSE(fs::exists(d / "PWNED"));
  EXPECT_FALSE(fs::exists("PWNED"));
}

TEST(ShellQuote, SafeWordsStayAsTheyAreAndNULEndsTheWord) {
  EXPECT_EQ(shell_quote("results/x.h5"), "results/x.h5");
  EXPECT_EQ(shell_quote("--time=01:00:00"), "--time=01:00:00");
  EXPECT_EQ(shell_quote("a b"), "'a b'");
  EXPECT_EQ(shell_quote("a\nb"), "$'a\\x0ab'");
  // A NUL: bash reads up to it (an argv or a path never holds one).
  const fs::path d = scratch.fresh_dir("nul");
  const auto got = bash_reads({std::string("ab\0cd", 5)}, d);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], "ab");
}

TEST(ShellQuote, ControlByteNamesTheFirstOne) {
  EXPECT_EQ(control_byte_in("debug"), "");
  EXPECT_EQ(control_byte_in("a\nb"), "a newline");
  EXPECT_EQ(control_byte_in("a\rb"), "a carriage return");
  EXPECT_EQ(control_byte_in("a\x1b"), "byte 0x1b");
  EXPECT_EQ(control_byte_in("\x7f"), "byte 0x7f");
  EXPECT_EQ(control_byte_in("\xc3\xa9"), "");  // UTF-8 is text
}
