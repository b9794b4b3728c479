// Small text helpers every command shares: a duration as people read it, and a whole file as a string.
// Thread-safe: no shared state.
#pragma once

#include <string>

#include "common/util/status.h"

namespace lcerl {

// A number as the shortest text that reads back as the same value, for messages: 1.0000001 stays 1.0000001
// (not "1"), 1e30 stays 1e+30 (not 31 digits), and nan and inf read "nan", "inf", "-inf".
std::string NumberText(double value);

// text as a JSON string literal, quotes included: '"' and '\\' escaped, control characters left out (for file
// names and labels in the JSON lines commands print).
std::string JsonString(const std::string& text);

// "1h02m03s" (hours uncapped; negative durations print as 0h00m00s): progress lines' ETAs and run times.
std::string FormatDuration(double seconds);

// The whole file; NotFound naming the path if it cannot be opened.
StatusOr<std::string> ReadTextFile(const std::string& path);

// Writes text to path whole or not at all (a temp file beside it, renamed over path); IOError naming the path.
Status WriteTextFileAtomically(const std::string& path, const std::string& text);

}  // namespace lcerl
