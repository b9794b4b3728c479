#include "common/io/metrics_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/io/eval_scalars.h"
#include "common/io/event_file_reader.h"
#include "common/io/tfrecord.h"

namespace lcerl::io {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(MetricsWriter, WritesCsvAndEventsPerRole) {
  const std::string run = testing::TempDir() + "/lcerl_metrics_" + std::to_string(getpid());
  std::filesystem::remove_all(run);
  auto w = MetricsWriter::Open(run, "learner");
  ASSERT_TRUE(w.ok()) << w.status().ToString();
  EXPECT_EQ((*w)->csv_path(), run + "/metrics/learner.csv");
  EXPECT_EQ(std::filesystem::path((*w)->event_path()).parent_path().string(), run + "/metrics/learner");
  ASSERT_TRUE((*w)->Write(5000, 100.5, {{"learner/critic_loss", 0.1}, {"learner/mean_q", 2.0 / 3}}).ok());
  ASSERT_TRUE((*w)->Write(10000, 101.0, {{"learner/critic_loss", 0.05}}).ok());

  EXPECT_EQ(Slurp((*w)->csv_path()),
            "wall_time,step,tag,value\n"
            "100.5,5000,learner/critic_loss,0.10000000000000001\n"
            "100.5,5000,learner/mean_q,0.66666666666666663\n"
            "101,10000,learner/critic_loss,0.050000000000000003\n");
  auto events = ReadEventFile((*w)->event_path());
  ASSERT_TRUE(events.ok()) << events.status().ToString();
  ASSERT_EQ(events->scalars.size(), 3u);
  EXPECT_EQ(events->scalars[1].tag, "learner/mean_q");
  EXPECT_EQ(events->scalars[1].value, 2.0f / 3);
  EXPECT_EQ(events->scalars[2].step, 10000);

  // Reopened (a resumed run): the CSV continues without a second header; a new event file starts.
  const std::string first_events = (*w)->event_path();
  w->reset();
  auto again = MetricsWriter::Open(run, "learner");
  ASSERT_TRUE(again.ok());
  ASSERT_TRUE((*again)->Write(15000, 102.0, {{"learner/critic_loss", 0.25}}).ok());
  const std::string csv = Slurp((*again)->csv_path());
  EXPECT_EQ(csv.find("wall_time", 1), std::string::npos);
  EXPECT_NE(csv.find("102,15000,learner/critic_loss,0.25\n"), std::string::npos);
  EXPECT_NE((*again)->event_path(), first_events);
}

TEST(MetricsCsv, ReadsBackWhatTheWriterWroteExactly) {
  const std::string run = testing::TempDir() + "/lcerl_metrics_read_" + std::to_string(getpid());
  std::filesystem::remove_all(run);
  auto w = MetricsWriter::Open(run, "reference");
  ASSERT_TRUE(w.ok());
  std::vector<Scalar> scalars;
  AppendLearnerScalars(1200, 0.1, 2.0 / 3, &scalars);
  ASSERT_TRUE((*w)->Write(5000, 1797601806.5366087, scalars).ok());
  ASSERT_TRUE((*w)->Write(10000, 1797601807.25, {{kCriticLossTag, INFINITY}, {kMeanQTag, NAN}}).ok());
  const std::string path = (*w)->csv_path();
  auto rows = ParseMetricsCsv(Slurp(path) + "1797601808,15000,learner/mean_q,4", path);  // + a line being written
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  ASSERT_EQ(rows->size(), 5u) << "the unfinished last line is left out";
  EXPECT_EQ((*rows)[0].wall_time, 1797601806.5366087);
  EXPECT_EQ((*rows)[0].step, 5000);
  EXPECT_EQ((*rows)[0].tag, "learner/updates");
  EXPECT_EQ((*rows)[0].value, 1200);
  EXPECT_EQ((*rows)[2].tag, kMeanQTag);
  EXPECT_EQ((*rows)[2].value, 2.0 / 3);
  EXPECT_EQ((*rows)[3].value, INFINITY) << "a diverged loss reads back as what it was";
  EXPECT_TRUE(std::isnan((*rows)[4].value));
}

TEST(MetricsCsv, MalformedRowsAreNamedByLine) {
  const std::string header = "wall_time,step,tag,value\n";
  const auto problem = [&](const std::string& text) {
    auto rows = ParseMetricsCsv(text, "m.csv");
    return rows.ok() ? std::string("ok") : rows.status().message();
  };
  EXPECT_EQ(problem(header), "ok");
  EXPECT_NE(problem("").find("m.csv: empty"), std::string::npos);
  EXPECT_NE(problem("step,tag\n").find("m.csv: line 1: expected the header"), std::string::npos);
  EXPECT_NE(problem(header + "1,5,a,1\n1,x5,a,1\n").find("m.csv: line 3: step is not an integer"), std::string::npos);
  EXPECT_NE(problem(header + "1,5,a,one\n").find("line 2: value is not a number"), std::string::npos);
  EXPECT_NE(problem(header + "t,5,a,1\n").find("line 2: wall_time is not a number"), std::string::npos);
  EXPECT_NE(problem(header + "1,5,1\n").find("line 2: expected 4 fields"), std::string::npos);
  EXPECT_NE(problem(header + "1,5,,1\n").find("line 2: empty tag"), std::string::npos);
}

TEST(MetricsWriter, AResumeCutsBothFilesBackToTheCheckpointStep) {
  const std::string run = testing::TempDir() + "/lcerl_metrics_cut_" + std::to_string(getpid());
  std::filesystem::remove_all(run);
  std::string event_path;
  {
    auto w = MetricsWriter::Open(run, "trainer");
    ASSERT_TRUE(w.ok()) << w.status().ToString();
    for (int64_t step : {1000, 2000, 3000, 4000}) ASSERT_TRUE((*w)->Write(step, 100.0, {{"eval/return", 1.5}}).ok());
    event_path = (*w)->event_path();
  }
  // The crash cut a CSV line and an event record short.
  std::ofstream(run + "/metrics/trainer.csv", std::ios::app) << "100,5000,eval/ret";
  std::ofstream(event_path, std::ios::app | std::ios::binary) << EncodeRecord("an event the crash cut").substr(0, 10);

  ASSERT_TRUE(CutMetricsAfterStep(run, "trainer", 2000).ok());
  EXPECT_EQ(Slurp(run + "/metrics/trainer.csv"),
            "wall_time,step,tag,value\n"
            "100,1000,eval/return,1.5\n"
            "100,2000,eval/return,1.5\n");
  auto events = ReadEventFile(event_path);
  ASSERT_TRUE(events.ok()) << events.status().ToString();  // the damaged end is gone too
  ASSERT_EQ(events->scalars.size(), 2u);
  EXPECT_EQ(events->scalars[0].step, 1000);
  EXPECT_EQ(events->scalars[1].step, 2000);
  EXPECT_EQ(events->file_version, "brain.Event:2");  // records without a step stay

  // The resumed run writes 3000 again: once.
  auto resumed = MetricsWriter::Open(run, "trainer");
  ASSERT_TRUE(resumed.ok());
  ASSERT_TRUE((*resumed)->Write(3000, 200.0, {{"eval/return", 2.5}}).ok());
  EXPECT_EQ(Slurp(run + "/metrics/trainer.csv"),
            "wall_time,step,tag,value\n"
            "100,1000,eval/return,1.5\n"
            "100,2000,eval/return,1.5\n"
            "200,3000,eval/return,2.5\n");
  // A role that never wrote anything has nothing to cut.
  EXPECT_TRUE(CutMetricsAfterStep(run, "learner", 2000).ok());
  EXPECT_TRUE(CutMetricsAfterStep(run + "/nonexistent", "trainer", 0).ok());
}

TEST(MetricsWriter, RejectsTagsThatWouldBreakTheCsv) {
  const std::string run = testing::TempDir() + "/lcerl_metrics_tags_" + std::to_string(getpid());
  auto w = MetricsWriter::Open(run, "coordinator");
  ASSERT_TRUE(w.ok());
  EXPECT_EQ((*w)->Write(0, {{"a,b", 1}}).code(), Status::Code::kInvalidArgument);
  EXPECT_EQ((*w)->Write(0, {{"", 1}}).code(), Status::Code::kInvalidArgument);
  EXPECT_FALSE(MetricsWriter::Open(run, "../x").ok());
}

TEST(EvalScalars, TagsAndTheMaxOfBothActors) {
  std::vector<Scalar> td3 = EvalScalars({.rl_return_mean = 10, .rl_return_std = 1, .total_env_steps = 5000});
  ASSERT_EQ(td3.size(), 5u);  // no archive columns
  EXPECT_EQ(td3[0].tag, "eval/rl_return");
  EXPECT_EQ(td3[2].tag, "eval/max_return");
  EXPECT_EQ(td3[2].value, 10);
  std::vector<Scalar> lcerl = EvalScalars({10, 1, 30, 3, 7000, 2.5});
  ASSERT_EQ(lcerl.size(), 7u);
  EXPECT_EQ(lcerl[2].tag, "eval/best_archive_return");
  EXPECT_EQ(lcerl[4].tag, "eval/max_return");
  EXPECT_EQ(lcerl[4].value, 30);
  EXPECT_EQ(lcerl[5].value, 7000);
}

}  // namespace
}  // namespace lcerl::io
