// Event files: written by EventFileWriter, read back by ReadEventFile, and byte for byte what TensorBoard expects.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/io/event_file_reader.h"
#include "common/io/event_file_writer.h"
#include "common/io/tfrecord.h"

namespace lcerl::io {
namespace {

namespace fs = std::filesystem;

std::string FreshDir(const std::string& name) {
  const std::string dir = testing::TempDir() + "/lcerl_io_" + name + "_" + std::to_string(getpid());
  fs::remove_all(dir);
  return dir;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void Spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// The record of Event{wall_time: 1.5, step: 7, summary {value {tag: "a", simple_value: 0}}}, assembled by hand
// from the wire format: protobuf tags 0x09 (field 1, fixed64), 0x10 (2, varint), 0x2a (5, length-delimited);
// Summary 0x0a (1, length-delimited); Value 0x0a (1, string), 0x15 (2, fixed32). CRCs from a bitwise CRC-32C
// computed apart from the table used by the code.
const unsigned char kKnownRecord[] = {
    0x17, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00,  // length 23, little-endian
    0xe7, 0xce, 0xf8, 0x1e,                          // masked CRC32C of the length
    0x09, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf8, 0x3f,  // wall_time 1.5
    0x10, 0x07,                                            // step 7
    0x2a, 0x0a, 0x0a, 0x08, 0x0a, 0x01, 0x61,              // summary { value { tag "a"
    0x15, 0x00, 0x00, 0x00, 0x00,                          //   simple_value 0.0 (present: TensorBoard needs it) } }
    0x4f, 0x21, 0x69, 0xa5,                          // masked CRC32C of the data
};

TEST(EventFile, KnownRecordMatchesTheFormatsByteLayout) {
  const std::string dir = FreshDir("known");
  auto writer = EventFileWriter::Create(dir, 1000.25);
  ASSERT_TRUE(writer.ok()) << writer.status().ToString();
  ASSERT_TRUE((*writer)->WriteScalars(7, 1.5, {{"a", 0.0}}).ok());
  const std::string bytes = Slurp((*writer)->path());
  const std::string known(reinterpret_cast<const char*>(kKnownRecord), sizeof(kKnownRecord));
  ASSERT_GT(bytes.size(), known.size());
  EXPECT_EQ(bytes.substr(bytes.size() - known.size()), known);

  // First record: Event{wall_time: 1000.25, file_version: "brain.Event:2"}.
  std::string first("\x09", 1);
  double wall = 1000.25;
  first.append(reinterpret_cast<const char*>(&wall), 8);  // the tests run on little-endian hosts
  first += "\x1a\x0d" "brain.Event:2";
  EXPECT_EQ(bytes.substr(0, bytes.size() - known.size()), EncodeRecord(first));
}

TEST(EventFile, NameIsTfeventsSecondsHostAndNeverOverwrites) {
  const std::string dir = FreshDir("name");
  auto a = EventFileWriter::Create(dir, 1234567890.9);
  auto b = EventFileWriter::Create(dir, 1234567890.1);
  ASSERT_TRUE(a.ok() && b.ok());
  char host[256] = {};
  gethostname(host, sizeof(host) - 1);
  EXPECT_EQ(fs::path((*a)->path()).filename().string(), std::string("events.out.tfevents.1234567890.") + host);
  EXPECT_EQ((*b)->path(), (*a)->path() + ".1");
}

TEST(EventFile, ReaderReturnsExactlyWhatWasWritten) {
  const std::string dir = FreshDir("roundtrip");
  auto writer = EventFileWriter::Create(dir, 50.0);
  ASSERT_TRUE(writer.ok());
  ASSERT_TRUE((*writer)->WriteScalars(0, 51.5, {{"eval/rl_return", 15.25}, {"eval/best_archive_return", -3}}).ok());
  ASSERT_TRUE((*writer)->WriteScalars(5000, 52.0, {{"learner/critic_loss", 0.125}}).ok());
  ASSERT_TRUE((*writer)->WriteScalars(1000000, 53.0, {}).ok());

  // Flushed after each batch: readable while the writer is still open.
  auto contents = ReadEventFile((*writer)->path());
  ASSERT_TRUE(contents.ok()) << contents.status().ToString();
  EXPECT_EQ(contents->file_version, "brain.Event:2");
  EXPECT_EQ(contents->records, 4u);
  ASSERT_EQ(contents->scalars.size(), 3u);
  const ScalarEvent expected[] = {{51.5, 0, "eval/rl_return", 15.25f},
                                  {51.5, 0, "eval/best_archive_return", -3.0f},
                                  {52.0, 5000, "learner/critic_loss", 0.125f}};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(contents->scalars[i].wall_time, expected[i].wall_time) << i;
    EXPECT_EQ(contents->scalars[i].step, expected[i].step) << i;
    EXPECT_EQ(contents->scalars[i].tag, expected[i].tag) << i;
    EXPECT_EQ(contents->scalars[i].value, expected[i].value) << i;
  }
}

class DamagedEventFile : public testing::Test {
 protected:
  void SetUp() override {
    auto writer = EventFileWriter::Create(FreshDir("damaged"), 10.0);
    ASSERT_TRUE(writer.ok());
    ASSERT_TRUE((*writer)->WriteScalars(1, 11.0, {{"eval/rl_return", 1.0}}).ok());
    ASSERT_TRUE((*writer)->WriteScalars(2, 12.0, {{"eval/rl_return", 2.0}}).ok());
    path_ = (*writer)->path();
    bytes_ = Slurp(path_);
    const std::string first = Slurp(path_).substr(0, 8);
    uint64_t first_length = 0;
    std::memcpy(&first_length, first.data(), 8);
    second_record_ = kRecordOverhead + first_length;
  }
  Status ReadBack() { return ReadEventFile(path_).status(); }

  std::string path_, bytes_;
  size_t second_record_ = 0;  // offset of the second record
};

TEST_F(DamagedEventFile, IntactFileReads) { EXPECT_TRUE(ReadBack().ok()); }

TEST_F(DamagedEventFile, TruncatedFileIsCorruptionNamingFileAndOffset) {
  // Inside the last record's CRC, its data, the second record's header, and the first record's data.
  for (size_t cut : {bytes_.size() - 1, bytes_.size() - 10, second_record_ + 5, size_t{20}}) {
    Spit(path_, bytes_.substr(0, cut));
    const Status s = ReadBack();
    EXPECT_EQ(s.code(), Status::Code::kCorruption) << cut;
    EXPECT_NE(s.message().find(path_), std::string::npos) << s.message();
    EXPECT_NE(s.message().find("truncated"), std::string::npos) << s.message();
    EXPECT_NE(s.message().find(" at offset "), std::string::npos) << s.message();
  }
}

TEST_F(DamagedEventFile, FlippedByteInDataIsDataCrcMismatch) {
  std::string bytes = bytes_;
  bytes[second_record_ + 14] ^= 0x01;
  Spit(path_, bytes);
  const Status s = ReadBack();
  EXPECT_EQ(s.code(), Status::Code::kCorruption);
  EXPECT_NE(s.message().find(path_ + ": data CRC mismatch at offset " + std::to_string(second_record_)),
            std::string::npos)
      << s.message();
}

TEST_F(DamagedEventFile, FlippedByteInLengthOrCrcIsCaught) {
  for (size_t at : {size_t{0}, second_record_ + 1, second_record_ + 9, bytes_.size() - 1}) {
    std::string bytes = bytes_;
    bytes[at] ^= 0x20;
    Spit(path_, bytes);
    const Status s = ReadBack();
    EXPECT_EQ(s.code(), Status::Code::kCorruption) << at;
    EXPECT_NE(s.message().find("CRC mismatch"), std::string::npos) << at << ": " << s.message();
  }
}

TEST(EventFile, MissingFileIsIOError) {
  EXPECT_EQ(ReadEventFile("/nonexistent/events.out.tfevents.1.x").status().code(), Status::Code::kIOError);
}

}  // namespace
}  // namespace lcerl::io
