// Small text helpers shared by the study commands: the UTC time stamp of logs, stores and lock files,
// quoting for the shell commands Talus prints or writes (the job scripts of `talus submit`), and
// whitespace trimming.
#pragma once
#include <string>
#include <vector>

namespace talus {

std::string now_utc();                         // "2026-12-13T14:00:00Z"
// One word for bash, on one line, whatever the bytes: as is when every byte is safe
// ([A-Za-z0-9_+./:=,@%-]), else '...' (a ' as '\''), or, when a control byte (0x01-0x1f, 0x7f: a
// newline, a carriage return) is in it, bash's $'...' with each control byte as \xHH. So no value
// quoted with it can start a new line of a script, in a command or in a comment. (A NUL cannot
// reach a shell: bash reads $'\x00' as the end of the word.)
std::string shell_quote(const std::string& s);
// "" when `s` has no control byte, else which one first ("a newline", "byte 0x1b"): for the
// messages that refuse a value a script cannot hold.
std::string control_byte_in(const std::string& s);
std::string trim(const std::string& s);
std::vector<std::string> lines_of(const std::string& text);  // the lines of `text`, without their newlines        // without leading and trailing blanks and newlines

}  // namespace talus
