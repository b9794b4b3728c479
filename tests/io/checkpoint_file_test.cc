// Checkpoint files on a real directory: what SaveCheckpoint writes reads back whole (header, state, arrays), older
// files are pruned, and every kind of damage or mismatch is refused with an error that names the file.
#include "common/io/checkpoint_file.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/io/checkpoint.pb.h"
#include "tests/support/run_files.h"

namespace lcerl::io {
namespace {

class CheckpointFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (std::filesystem::temp_directory_path() / ("lcerl_checkpoint_test_" + std::to_string(::getpid()))).string();
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // A state message and one array, as a role would save them.
  Status Save(uint64_t sequence, int keep = 2) {
    state_.clear_s();
    for (uint64_t w : {sequence, uint64_t{2}, uint64_t{3}, uint64_t{4}}) state_.add_s(w);
    array_ = "array bytes of checkpoint " + std::to_string(sequence);
    return SaveCheckpoint({dir_, "learner", sequence, static_cast<int64_t>(100 * sequence), "seed: 7"}, state_,
                          {{"replay.obs", array_}}, keep);
  }
  std::string Path(uint64_t sequence) const { return CheckpointPath(dir_, "learner", sequence); }

  std::string dir_;
  RngStream state_;
  std::string array_;
};

TEST_F(CheckpointFileTest, WhatIsSavedReadsBackWhole) {
  ASSERT_TRUE(Save(3).ok());
  RngStream read;
  auto contents = ReadCheckpointState(Path(3), "learner", 3, "seed: 7", &read);
  ASSERT_TRUE(contents.ok()) << contents.status().ToString();
  EXPECT_EQ(read.SerializeAsString(), state_.SerializeAsString());
  EXPECT_EQ(contents->header.role(), "learner");
  EXPECT_EQ(contents->header.sequence(), 3u);
  EXPECT_EQ(contents->header.counted_steps(), 300);
  EXPECT_EQ(contents->header.format_version(), kCheckpointFormatVersion);
  ASSERT_EQ(contents->blobs.size(), 1u);
  EXPECT_EQ(contents->header.blob_names(0), "replay.obs");
  EXPECT_EQ(contents->blobs[0], array_);
}

TEST_F(CheckpointFileTest, KeepsTheNewestAndIgnoresOtherFiles) {
  for (uint64_t s = 1; s <= 4; ++s) ASSERT_TRUE(Save(s, /*keep=*/2).ok());
  std::ofstream(dir_ + "/learner-00000009.ckpt.tmp-1") << "half a write";
  std::ofstream(dir_ + "/coordinator-00000007.ckpt") << "another role";
  EXPECT_EQ(ListCheckpoints(dir_, "learner"), (std::vector<uint64_t>{3, 4}));
  EXPECT_EQ(ListCheckpoints(dir_, "coordinator"), (std::vector<uint64_t>{7}));
  EXPECT_TRUE(ListCheckpoints(dir_ + "/missing", "learner").empty());
}

TEST_F(CheckpointFileTest, DamageAndMismatchesAreRefusedNamingTheFile) {
  ASSERT_TRUE(Save(1).ok());
  const std::string good = testing::ReadFile(Path(1));
  RngStream read;
  auto expect_refused = [&](const std::string& bytes, Status::Code code, const std::string& what) {
    std::ofstream(Path(1), std::ios::binary | std::ios::trunc) << bytes;
    auto contents = ReadCheckpointState(Path(1), "learner", 1, "seed: 7", &read);
    ASSERT_FALSE(contents.ok()) << what;
    EXPECT_EQ(contents.status().code(), code) << what << ": " << contents.status().ToString();
    EXPECT_NE(contents.status().ToString().find(Path(1)), std::string::npos) << contents.status().ToString();
  };
  std::string flipped = good;
  flipped[flipped.size() / 2] ^= 0x20;
  expect_refused(flipped, Status::Code::kCorruption, "a flipped byte");
  expect_refused(good.substr(0, good.size() - 5), Status::Code::kCorruption, "a truncated file");
  expect_refused("", Status::Code::kCorruption, "an empty file");

  std::ofstream(Path(1), std::ios::binary | std::ios::trunc) << good;
  auto other_config = ReadCheckpointState(Path(1), "learner", 1, "seed: 8", &read);
  EXPECT_EQ(other_config.status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(ReadCheckpointFile(Path(1), "coordinator", 1).status().code(), Status::Code::kCorruption);
  EXPECT_EQ(ReadCheckpointFile(Path(1), "learner", 2).status().code(), Status::Code::kCorruption);
  // An earlier schema's config text is accepted through the normalizer.
  auto normalized = ReadCheckpointState(Path(1), "learner", 1, "seed: 7 # v2", &read,
                                        [](const std::string& text) { return text + " # v2"; });
  EXPECT_TRUE(normalized.ok()) << normalized.status().ToString();
}

TEST_F(CheckpointFileTest, AnUnwritableDirectoryIsAnIoErrorAndLosesNothing) {
  ASSERT_TRUE(Save(1).ok());
  std::filesystem::create_directories(dir_ + "/blocked");
  std::ofstream(dir_ + "/blocked/file") << "x";
  RngStream state;
  const Status s = SaveCheckpoint({dir_ + "/blocked/file", "learner", 2, 0, ""}, state, {}, 1);
  EXPECT_EQ(s.code(), Status::Code::kIOError) << s.ToString();
  EXPECT_EQ(ListCheckpoints(dir_, "learner"), (std::vector<uint64_t>{1}));
}

}  // namespace
}  // namespace lcerl::io
