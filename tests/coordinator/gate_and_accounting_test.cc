// The late-start gate (paper eq. 1, early-stop ablation) and step accounting in both counting modes.
#include <gtest/gtest.h>

#include "common/config/config.h"
#include "coordinator/late_start_gate.h"
#include "coordinator/step_accounting.h"

namespace lcerl::coordinator {
namespace {

TEST(LateStartGate, OpensExactlyAtDeltaTimesBudget) {
  LateStartGateOptions options;
  options.delta = 0.2;
  options.counted_budget = 300000;
  const LateStartGate gate(options);
  EXPECT_EQ(gate.late_start_step(), 60000);
  EXPECT_FALSE(gate.IsOpen(0));
  EXPECT_FALSE(gate.IsOpen(59999));
  EXPECT_TRUE(gate.IsOpen(60000));
  EXPECT_TRUE(gate.IsOpen(299999));
  EXPECT_EQ(gate.early_stop_step(), -1);
}

TEST(LateStartGate, NonIntegerThresholdRoundsUp) {
  LateStartGateOptions options;
  options.delta = 0.25;
  options.counted_budget = 1001;  // T_EA = 250.25: j = 250 is below it, 251 is not
  const LateStartGate gate(options);
  EXPECT_FALSE(gate.IsOpen(250));
  EXPECT_TRUE(gate.IsOpen(251));
  options.delta = 1.0 / 3.0;
  options.counted_budget = 3000;  // 999.999... in floating point: still 1000
  EXPECT_EQ(LateStartGate(options).late_start_step(), 1000);
}

TEST(LateStartGate, OffRunsEaFromTheFirstEpisode) {
  LateStartGateOptions options;
  options.late_start = false;
  options.delta = 0.2;
  options.counted_budget = 300000;
  const LateStartGate gate(options);
  EXPECT_EQ(gate.late_start_step(), 0);
  EXPECT_TRUE(gate.IsOpen(0));
  EXPECT_TRUE(gate.IsOpen(17));
}

TEST(LateStartGate, EarlyStopClosesIt) {
  LateStartGateOptions options;
  options.delta = 0.2;
  options.early_stop_fraction = 0.6;
  options.counted_budget = 1000;
  const LateStartGate gate(options);
  EXPECT_FALSE(gate.IsOpen(199));
  EXPECT_TRUE(gate.IsOpen(200));
  EXPECT_TRUE(gate.IsOpen(599));
  EXPECT_FALSE(gate.IsOpen(600));
  EXPECT_FALSE(gate.IsOpen(999));
}

TEST(LateStartGate, FromConfig) {
  auto config = config::LoadRunConfig("", {"budget.counted_steps=5000", "lcerl.delta=0.4",
                                           "lcerl.early_stop_fraction=0.8"});
  ASSERT_TRUE(config.ok()) << config.status().ToString();
  const LateStartGate gate = LateStartGate::FromConfig(*config);
  EXPECT_EQ(gate.late_start_step(), 2000);
  EXPECT_EQ(gate.early_stop_step(), 4000);
}

// A scripted generation: RL episode of 100 steps, f_before 50, a DOPM child with two rounds (30, 40, 35, 45),
// an SGD child's evaluation 20, three elite episodes 10, 20, 30.
void PlayScriptedGeneration(StepAccounting& steps) {
  steps.Record(EpisodeKind::kRl, 100);
  steps.Record(EpisodeKind::kFitness, 50);
  for (int s : {30, 40, 35, 45}) steps.Record(EpisodeKind::kFitness, s);
  steps.Record(EpisodeKind::kFitness, 20);
  for (int s : {10, 20, 30}) steps.Record(EpisodeKind::kElite, s);
}

TEST(StepAccounting, PaperLiteralCountsOnlyRlAndEliteSteps) {
  StepAccounting steps(config::PAPER_LITERAL);
  PlayScriptedGeneration(steps);
  EXPECT_EQ(steps.counted_steps(), 100 + 10 + 20 + 30);
  EXPECT_EQ(steps.total_env_steps(), 160 + 50 + 30 + 40 + 35 + 45 + 20);
  EXPECT_FALSE(steps.Counts(EpisodeKind::kFitness));
}

TEST(StepAccounting, EveryStepCountsFitnessEpisodesToo) {
  StepAccounting steps(config::EVERY_STEP);
  PlayScriptedGeneration(steps);
  EXPECT_EQ(steps.counted_steps(), 380);
  EXPECT_EQ(steps.total_env_steps(), 380);
}

}  // namespace
}  // namespace lcerl::coordinator
