// Fuzz target: the tfevents reader (common/io/event_file_reader.h) and its TFRecord framing. A file that reads
// has at least one record per scalar-carrying event and a file_version only if some record held one.
#include <cstdint>
#include <string>

#include "common/io/event_file_reader.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = lcerl::fuzz::RawOrReframed(data, size);
  auto contents = lcerl::io::ParseEventFile(bytes, "fuzz.tfevents");
  if (!contents.ok()) return 0;
  FUZZ_CHECK(contents->records >= 1 || (contents->scalars.empty() && contents->file_version.empty()));
  FUZZ_CHECK(bytes.size() >= contents->records * lcerl::io::kRecordOverhead);
  return 0;
}
