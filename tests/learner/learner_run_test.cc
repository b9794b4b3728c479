// LearnerRun (learner/learner_run.h): what each lockstep command does to j, the curve's rows and the trainer, on
// real Hopper episodes and real TD3 updates, without DDS; and a checkpoint that continues bit for bit.
#include "learner/learner_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <utility>
#include <vector>

#include "common/config/config.h"
#include "tests/support/run_files.h"

namespace lcerl::learner {
namespace {

const bool kModelDirSet = [] { return setenv("LCERL_MODEL_DIR", LCERL_TEST_MODEL_DIR, 0) == 0; }();

config::RunConfig TinyConfig(std::vector<std::string> more = {}) {
  std::vector<std::string> overrides = {"task.name=Hopper-v4", "budget.counted_steps=600", "td3.start_steps=50",
                                        "td3.hidden_width=16", "td3.batch_size=8", "td3.threads=1",
                                        "eval.interval_steps=100", "eval.episodes=1", "seed=7"};
  overrides.insert(overrides.end(), more.begin(), more.end());
  auto config = config::LoadRunConfig("", overrides);
  EXPECT_TRUE(config.ok()) << config.status().ToString();
  return *config;
}

std::unique_ptr<LearnerRun> MakeRun(const config::RunConfig& config) {
  auto run = LearnerRun::Create(config, {[] { return false; }, [] {}});
  EXPECT_TRUE(run.ok()) << run.status().ToString();
  return std::move(*run);
}

std::vector<uint64_t> Labels(const msg::LearnerReport& r) { return r.eval_steps(); }

// An elite episode of `length` steps, transition k carrying reward k (so the trainer sees distinct data).
LearnerRun::EliteSource ScriptedElites(const std::map<uint64_t, int64_t>& lengths, int obs_dim, int act_dim,
                                       std::vector<std::pair<uint64_t, int64_t>>* asked) {
  return [=](uint64_t task, int64_t k, EliteInbox::Step* step) {
    asked->push_back({task, k});
    if (k >= lengths.at(task)) return LearnerRun::Fetch::kEnded;
    step->obs.assign(obs_dim, 0.01f * static_cast<float>(k));
    step->next_obs.assign(obs_dim, 0.01f * static_cast<float>(k + 1));
    step->action.assign(act_dim, 0.1f);
    step->reward = static_cast<float>(k);
    step->terminated = false;
    return LearnerRun::Fetch::kStep;
  };
}

TEST(LearnerRun, RlEpisodesMeasureAtEveryMultipleOfTheIntervalAtThatStep) {
  const config::RunConfig config = TinyConfig();
  auto run = MakeRun(config);
  msg::LearnerReport report;
  run->MaybeEvaluate(&report);
  ASSERT_EQ(Labels(report), std::vector<uint64_t>{0});
  int64_t before = 0;
  while (run->counted() < 250) {
    run->RlEpisode(&report);
    EXPECT_GT(run->counted(), before) << "an episode counts at least one step";
    before = run->counted();
  }
  // Every multiple reached, measured at that exact j (lockstep rows are the reference runner's).
  std::vector<uint64_t> expected;
  for (uint64_t label = 0; label <= static_cast<uint64_t>(run->counted()); label += 100) expected.push_back(label);
  EXPECT_EQ(Labels(report), expected);
  EXPECT_EQ(report.eval_counted_steps(), expected);
  EXPECT_GT(run->trainer().td3().updates(), 0);  // past the warm-up: one update per stored step
  EXPECT_EQ(run->trainer().td3().updates(), run->counted() - 50 + 1);
}

TEST(LearnerRun, ElitesAreAppliedInOrderStepByStepAndCutAtTheBudget) {
  const config::RunConfig config = TinyConfig({"budget.counted_steps=12"});
  auto run = MakeRun(config);
  std::vector<std::pair<uint64_t, int64_t>> asked;
  const int obs = run->spec().obs_dim, act = run->spec().action_dim;
  msg::LearnerReport report;
  // Task 5 runs 4 steps; task 3 would run 20 but the budget (12) ends it after 8; task 9 gets nothing.
  ASSERT_TRUE(run->ApplyElites({5, 3, 9}, ScriptedElites({{5, 4}, {3, 20}, {9, 6}}, obs, act, &asked), &report));
  EXPECT_EQ(report.elite_steps(), (std::vector<uint64_t>{4, 8}));
  EXPECT_EQ(run->counted(), 12);
  EXPECT_EQ(run->trainer().stored_transitions(), 12);  // every elite step is stored
  std::vector<std::pair<uint64_t, int64_t>> expected;
  for (int64_t k = 0; k <= 4; ++k) expected.push_back({5, k});  // k = 4: "ended" closes task 5
  for (int64_t k = 0; k < 8; ++k) expected.push_back({3, k});
  EXPECT_EQ(asked, expected);
  EXPECT_EQ(Labels(report), std::vector<uint64_t>{0});  // j passed 0 only (interval 100)
}

TEST(LearnerRun, ElitesStopPartWayWhenTheSourceSaysStopping) {
  auto run = MakeRun(TinyConfig());
  msg::LearnerReport report;
  int calls = 0;
  const int obs = run->spec().obs_dim, act = run->spec().action_dim;
  const bool complete = run->ApplyElites(
      {1}, [&](uint64_t, int64_t, EliteInbox::Step* step) {
        if (++calls > 3) return LearnerRun::Fetch::kStopped;
        step->obs.assign(obs, 0.f);
        step->next_obs.assign(obs, 0.f);
        step->action.assign(act, 0.f);
        return LearnerRun::Fetch::kStep;
      },
      &report);
  EXPECT_FALSE(complete);
  EXPECT_EQ(run->counted(), 3);
}

TEST(LearnerRun, FitnessStepsAdvanceJAndMeasureEachMultiplePassedAtTheCurrentJ) {
  auto run = MakeRun(TinyConfig({"budget.counted_steps=650"}));
  msg::LearnerReport report;
  run->MaybeEvaluate(&report);
  run->CountFitness({250, 30, 400}, &report);
  EXPECT_EQ(run->counted(), 680);
  EXPECT_EQ(run->trainer().stored_transitions(), 0);  // fitness steps advance j, but nothing enters D
  // Labels are the multiples; the j at the measurement is the evaluation's end that passed them.
  EXPECT_EQ(Labels(report), (std::vector<uint64_t>{0, 100, 200, 300, 400, 500, 600}));
  EXPECT_EQ(report.eval_counted_steps(), (std::vector<uint64_t>{0, 250, 250, 680, 680, 680, 680}));
  // The budget's row is written once, by Finish, only when not written already.
  msg::LearnerReport finish;
  run->Finish(&finish);
  EXPECT_EQ(Labels(finish), std::vector<uint64_t>{650});
  msg::LearnerReport again;
  run->Finish(&again);
  EXPECT_TRUE(again.eval_steps().empty());
}

TEST(LearnerRun, RestoredFromACheckpointContinuesBitForBit) {
  const config::RunConfig config = TinyConfig();
  auto uninterrupted = MakeRun(config);
  auto first = MakeRun(config);
  msg::LearnerReport a, b;
  for (int e = 0; e < 3; ++e) {
    uninterrupted->RlEpisode(&a);
    first->RlEpisode(&b);
  }
  ASSERT_EQ(uninterrupted->counted(), first->counted());
  LearnerServiceState state;
  std::vector<io::CheckpointBlob> blobs;
  first->SaveTo(&state, &blobs);
  const std::string path = lcerl::testing::FreshTempDir("learner_run", "restore") + "/learner-00000001.ckpt";
  io::CheckpointHeader header;
  header.set_role("learner");
  header.set_sequence(1);
  header.set_config_text(config::DefiningConfigText(config));
  ASSERT_TRUE(io::WriteCheckpointFile(path, header, state, blobs).ok());
  first.reset();  // the process died

  auto resumed = MakeRun(config);
  LearnerServiceState read;
  auto contents = io::ReadCheckpointState(path, "learner", 1, config::DefiningConfigText(config), &read);
  ASSERT_TRUE(contents.ok()) << contents.status().ToString();
  ASSERT_TRUE(resumed->RestoreFrom(read, *contents).ok());
  EXPECT_EQ(resumed->counted(), uninterrupted->counted());
  msg::LearnerReport c, d;
  for (int e = 0; e < 3; ++e) {
    uninterrupted->RlEpisode(&c);
    resumed->RlEpisode(&d);
  }
  EXPECT_EQ(resumed->counted(), uninterrupted->counted());
  EXPECT_EQ(resumed->trainer().td3().actor(), uninterrupted->trainer().td3().actor());
  EXPECT_EQ(resumed->trainer().stored_transitions(), uninterrupted->trainer().stored_transitions());
  EXPECT_EQ(d.eval_steps(), c.eval_steps());
  EXPECT_EQ(d.eval_return_mean(), c.eval_return_mean());
}

// A checkpoint under a valid CRC whose contents do not make sense is refused, naming what: j past the budget, a
// non-finite actor parameter, a negative second moment of Adam, a non-finite transition in the replay buffer.
TEST(LearnerRun, ARestoredStateThatDoesNotMakeSenseIsCorruptionNamingWhat) {
  const config::RunConfig config = TinyConfig();
  auto run = MakeRun(config);
  msg::LearnerReport report;
  for (int e = 0; e < 3; ++e) run->RlEpisode(&report);
  LearnerServiceState good;
  std::vector<io::CheckpointBlob> blobs;
  run->SaveTo(&good, &blobs);
  io::CheckpointContents contents;
  for (const io::CheckpointBlob& b : blobs) {
    contents.header.add_blob_names(b.name);
    contents.blobs.emplace_back(b.bytes);
  }
  auto expect_corruption = [&](const LearnerServiceState& state, const io::CheckpointContents& with,
                               const std::string& what) {
    auto fresh = MakeRun(config);
    const Status s = fresh->RestoreFrom(state, with);
    EXPECT_EQ(s.code(), Status::Code::kCorruption) << what << ": " << s.ToString();
    EXPECT_NE(s.message().find(what), std::string::npos) << s.message();
  };
  LearnerServiceState bad = good;
  bad.set_counted_steps(config.budget().counted_steps() + 1);
  expect_corruption(bad, contents, "is outside [0, ");
  bad = good;
  bad.mutable_trainer()->mutable_td3()->set_actor(5, std::nanf(""));
  expect_corruption(bad, contents, "actor: parameter 5 is nan");
  bad = good;
  ASSERT_GT(bad.trainer().td3().critics(0).adam().v_size(), 0);
  bad.mutable_trainer()->mutable_td3()->mutable_critics(0)->mutable_adam()->set_v(0, -1.0f);
  expect_corruption(bad, contents, "second moment 0 is -1");
  io::CheckpointContents bad_contents = contents;
  for (size_t i = 0; i < bad_contents.blobs.size(); ++i) {
    if (bad_contents.header.blob_names(static_cast<int>(i)) != "replay.next_obs") continue;
    const float nan = std::nanf("");
    std::memcpy(bad_contents.blobs[i].data() + 3 * sizeof(float), &nan, sizeof(float));
  }
  expect_corruption(good, bad_contents, "replay.next_obs[3] is nan");
  auto fresh = MakeRun(config);
  EXPECT_TRUE(fresh->RestoreFrom(good, contents).ok());
}

TEST(LearnerRun, RefusesAsyncWithEveryStepCounting) {
  auto every_step = LearnerRun::Create(TinyConfig({"service.mode=ASYNC", "budget.counting=EVERY_STEP"}),
                                       {[] { return false; }, [] {}});
  ASSERT_FALSE(every_step.ok());
  EXPECT_NE(every_step.status().message().find("EVERY_STEP"), std::string::npos);
}

}  // namespace
}  // namespace lcerl::learner
