// What the fuzz targets share: FUZZ_CHECK, an invariant that aborts with a message (libFuzzer and the corpus
// replay both report an abort as a failure), and ReframeAsRecords, which wraps the pieces of an input in valid
// TFRecord framing so that mutations reach the parsers behind the CRC checks.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "common/io/tfrecord.h"

#define FUZZ_CHECK(condition)                                                                  \
  do {                                                                                         \
    if (!(condition)) {                                                                        \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #condition);  \
      std::abort();                                                                            \
    }                                                                                          \
  } while (0)

namespace lcerl::fuzz {

// Pieces of the input are separated by this marker; each becomes one record with correct lengths and CRCs.
inline constexpr std::string_view kRecordSeparator = "|rec|";

inline std::string ReframeAsRecords(std::string_view input) {
  std::string framed;
  for (;;) {
    const size_t at = input.find(kRecordSeparator);
    framed += io::EncodeRecord(input.substr(0, at));
    if (at == std::string_view::npos) return framed;
    input.remove_prefix(at + kRecordSeparator.size());
  }
}

// An input whose first byte is odd is taken as it is (the framing itself is fuzzed); an even one is reframed.
inline std::string RawOrReframed(const uint8_t* data, size_t size) {
  if (size == 0) return {};
  const std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  return data[0] % 2 ? std::string(rest) : ReframeAsRecords(rest);
}

}  // namespace lcerl::fuzz
