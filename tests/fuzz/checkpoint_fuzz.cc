// Fuzz target: checkpoint files (common/io/checkpoint_file.h): framing, header, role, sequence and array sizes.
// A checkpoint that reads holds exactly the arrays its header names, each of the size the header gives.
// (What each role then does with its state record is not fuzzed here yet.)
#include <cstdint>
#include <string>

#include "common/io/checkpoint_file.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes = lcerl::fuzz::RawOrReframed(data, size);
  for (const char* role : {"learner", "coordinator", "reference", "trainer"}) {
    for (uint64_t sequence : {uint64_t{1}, uint64_t{2}}) {
      auto contents = lcerl::io::ParseCheckpoint(bytes, "fuzz.ckpt", role, sequence);
      if (!contents.ok()) continue;
      const lcerl::io::CheckpointHeader& header = contents->header;
      FUZZ_CHECK(header.role() == role && header.sequence() == sequence);
      FUZZ_CHECK(header.format_version() == lcerl::io::kCheckpointFormatVersion);
      FUZZ_CHECK(static_cast<int>(contents->blobs.size()) == header.blob_names_size());
      for (int i = 0; i < header.blob_names_size(); ++i) FUZZ_CHECK(contents->blobs[i].size() == header.blob_bytes(i));
    }
  }
  return 0;
}
