// RecordFile (common/io/record_file.h): records reach the disk line by line, a checkpoint's length cuts the file
// back exactly, and a file shorter than a checkpoint says is refused rather than padded.
#include "common/io/record_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/run_files.h"

namespace lcerl::io {
namespace {

std::string Contents(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(RecordFile, EachAppendIsOnDiskAtOnce) {
  const std::string path = lcerl::testing::FreshTempDir("record_file", "append") + "/curve.csv";
  auto file = RecordFile::Create(path, "a,b\n");
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  EXPECT_EQ(Contents(path), "a,b\n");  // a reader sees the header before any row
  ASSERT_TRUE(file->Append("1,2\n").ok());
  EXPECT_EQ(Contents(path), "a,b\n1,2\n");
  ASSERT_TRUE(file->Close().ok());
  EXPECT_FALSE(file->Append("3,4\n").ok());  // after Close: an error, not a crash
  EXPECT_TRUE(file->Close().ok());
}

TEST(RecordFile, ReopenCutsBackToTheSyncedLengthAndAppends) {
  const std::string path = lcerl::testing::FreshTempDir("record_file", "reopen") + "/generations.jsonl";
  uint64_t at_checkpoint = 0;
  {
    auto file = RecordFile::Create(path, "");
    ASSERT_TRUE(file.ok());
    ASSERT_TRUE(file->Append("{\"g\":0}\n").ok());
    auto length = file->Sync();
    ASSERT_TRUE(length.ok()) << length.status().ToString();
    at_checkpoint = *length;
    EXPECT_EQ(at_checkpoint, std::string("{\"g\":0}\n").size());
    ASSERT_TRUE(file->Append("{\"g\":1}\n").ok());  // written after the checkpoint, then the process died
  }
  auto resumed = RecordFile::Reopen(path, at_checkpoint);
  ASSERT_TRUE(resumed.ok()) << resumed.status().ToString();
  EXPECT_EQ(Contents(path), "{\"g\":0}\n");
  ASSERT_TRUE(resumed->Append("{\"g\":1,\"again\":true}\n").ok());
  ASSERT_TRUE(resumed->Close().ok());
  EXPECT_EQ(Contents(path), "{\"g\":0}\n{\"g\":1,\"again\":true}\n");
}

TEST(RecordFile, ReopenRefusesAFileShorterThanTheCheckpoint) {
  const std::string dir = lcerl::testing::FreshTempDir("record_file", "short");
  const std::string path = dir + "/curve.csv";
  {
    std::ofstream out(path);
    out << "a,b\n";
  }
  auto resumed = RecordFile::Reopen(path, 100);
  ASSERT_FALSE(resumed.ok());
  EXPECT_EQ(resumed.status().code(), Status::Code::kCorruption);
  EXPECT_NE(resumed.status().message().find(path), std::string::npos) << resumed.status().message();
  EXPECT_NE(resumed.status().message().find("100"), std::string::npos) << resumed.status().message();
  EXPECT_EQ(Contents(path), "a,b\n");  // left as it was

  auto missing = RecordFile::Reopen(dir + "/generations.jsonl", 0);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), Status::Code::kCorruption);
  EXPECT_NE(missing.status().message().find("generations.jsonl"), std::string::npos);
}

TEST(RecordFile, CreateNamesAPathItCannotWrite) {
  auto file = RecordFile::Create("/nonexistent-dir-for-lcerl/curve.csv", "x\n");
  ASSERT_FALSE(file.ok());
  EXPECT_EQ(file.status().code(), Status::Code::kIOError);
  EXPECT_NE(file.status().message().find("/nonexistent-dir-for-lcerl/curve.csv"), std::string::npos);
}

}  // namespace
}  // namespace lcerl::io
