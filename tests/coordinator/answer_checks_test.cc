// Answer checks (coordinator/answer_checks.h): a report, states or an SGD child that cannot answer what was asked.
#include "coordinator/answer_checks.h"

#include <gtest/gtest.h>

#include "common/dds/vocabulary.h"

namespace lcerl::coordinator {
namespace {

const AnswerLimits kLimits{/*budget_steps=*/3000, /*max_episode_steps=*/1000};

msg::LearnerCommand Command(std::string_view kind, uint64_t id) {
  msg::LearnerCommand c;
  c.command_id(id);
  c.kind(std::string(kind));
  return c;
}

msg::LearnerReport Report(uint64_t id, uint64_t counted) {
  msg::LearnerReport r;
  r.command_id(id);
  r.counted_steps(counted);
  return r;
}

TEST(AnswerChecks, AnRlEpisodeAddsAtMostOneEpisodeAndJStaysWithinTheBudget) {
  const msg::LearnerCommand episode = Command(dds::learner_command::kRlEpisode, 4);
  EXPECT_EQ(ReportMismatch(episode, Report(4, 2000), 1000, kLimits), "");
  EXPECT_EQ(ReportMismatch(episode, Report(4, 1000), 1000, kLimits), "") << "at the budget: nothing added";
  EXPECT_NE(ReportMismatch(episode, Report(4, 2001), 1000, kLimits).find("at most 1000"), std::string::npos);
  EXPECT_NE(ReportMismatch(episode, Report(4, 999), 1000, kLimits).find("behind"), std::string::npos);
  EXPECT_NE(ReportMismatch(episode, Report(4, 3001), 2500, kLimits).find("past the budget of 3000"), std::string::npos);
  EXPECT_NE(ReportMismatch(episode, Report(5, 1500), 1000, kLimits).find("answers command 5, not 4"),
            std::string::npos);
}

TEST(AnswerChecks, ElitesReportAtMostTheirEpisodes) {
  msg::LearnerCommand elites = Command(dds::learner_command::kElites, 7);
  elites.elite_task_ids({11, 12});
  msg::LearnerReport r = Report(7, 1500);
  r.elite_steps({1000, 500});
  EXPECT_EQ(ReportMismatch(elites, r, 0, kLimits), "");
  r.elite_steps({500});  // the budget ended the elites after the first
  EXPECT_EQ(ReportMismatch(elites, r, 1000, kLimits), "");
  r.elite_steps({1000, 250, 1000});
  EXPECT_NE(ReportMismatch(elites, r, 0, kLimits).find("3 elites applied of 2"), std::string::npos);
  r.elite_steps({1001});
  EXPECT_NE(ReportMismatch(elites, r, 0, kLimits).find("1001 steps of one elite"), std::string::npos);
  r = Report(7, 2500);
  EXPECT_NE(ReportMismatch(elites, r, 0, kLimits).find("2 episodes have at most 2000"), std::string::npos);
}

TEST(AnswerChecks, FitnessStepsAddAtMostTheirSumAndRestoreTakesAnyJWithinTheBudget) {
  msg::LearnerCommand fitness = Command(dds::learner_command::kFitnessSteps, 3);
  fitness.fitness_steps({200, 300});
  EXPECT_EQ(ReportMismatch(fitness, Report(3, 1500), 1000, kLimits), "");
  EXPECT_NE(ReportMismatch(fitness, Report(3, 1501), 1000, kLimits), "");
  // EVERY_STEP: a generation's fitness steps may carry j past the budget at once; after that, j stays.
  EXPECT_EQ(ReportMismatch(fitness, Report(3, 3400), 2900, kLimits), "");
  msg::LearnerCommand elites = Command(dds::learner_command::kElites, 4);
  elites.elite_task_ids({21});
  EXPECT_EQ(ReportMismatch(elites, Report(4, 3400), 3400, kLimits), "");
  EXPECT_NE(ReportMismatch(elites, Report(4, 3401), 3400, kLimits).find("past the budget"), std::string::npos);
  EXPECT_EQ(ReportMismatch(Command(dds::learner_command::kFinish, 5), Report(5, 3400), 3400, kLimits), "");
  const msg::LearnerCommand restore = Command(dds::learner_command::kRestore, 1);
  EXPECT_EQ(ReportMismatch(restore, Report(1, 2500), 0, kLimits), "");
  EXPECT_EQ(ReportMismatch(restore, Report(1, 500), 2000, kLimits), "") << "a fresh learner's j is the checkpoint's";
  EXPECT_NE(ReportMismatch(restore, Report(1, 3500), 0, kLimits), "");
  EXPECT_EQ(ProgressMismatch(Report(0, 2000), 1500, kLimits), "");
  EXPECT_NE(ProgressMismatch(Report(0, 1000), 1500, kLimits), "");
  EXPECT_NE(ProgressMismatch(Report(0, 25000), 1500, kLimits), "");
}

TEST(AnswerChecks, AnMemgEpisodeIsADayWhateverMaxEpisodeStepsSays) {
  config::RunConfig memg;
  memg.mutable_task()->set_name("MEMG-v0");
  memg.mutable_task()->set_max_episode_steps(10);
  memg.mutable_budget()->set_counted_steps(5000);
  EXPECT_EQ(AnswerLimitsOf(memg).max_episode_steps, 24u);
  EXPECT_EQ(AnswerLimitsOf(memg).budget_steps, 5000u);
  config::RunConfig hopper;
  hopper.mutable_task()->set_name("Hopper-v4");
  hopper.mutable_task()->set_max_episode_steps(300);
  EXPECT_EQ(AnswerLimitsOf(hopper).max_episode_steps, 300u);
}

TEST(AnswerChecks, StatesAreAtMostTheCountAskedInTheActorsWidth) {
  msg::StateSampleRequest asked;
  asked.request_id(5);
  asked.count(128);
  msg::StateSampleReply reply;
  reply.request_id(5);
  reply.count(128);
  reply.obs_dim(11);
  reply.states(std::vector<float>(128 * 11));
  EXPECT_EQ(ReplyMismatch(asked, 11, reply), "");
  EXPECT_EQ(ReplyMismatch(asked, 0, reply), "") << "width not known yet";
  EXPECT_NE(ReplyMismatch(asked, 17, reply).find("width 11; the actors take 17"), std::string::npos);
  reply.count(64);  // a buffer with fewer states than asked
  reply.states(std::vector<float>(64 * 11));
  EXPECT_EQ(ReplyMismatch(asked, 11, reply), "");
  reply.count(1024);
  reply.states(std::vector<float>(1024 * 11));
  EXPECT_NE(ReplyMismatch(asked, 11, reply).find("1024 states for a request of 128"), std::string::npos);
  reply.count(64);
  EXPECT_NE(ReplyMismatch(asked, 11, reply), "") << "numbers and count disagree";
}

TEST(AnswerChecks, AnSgdChildIsTheChildAskedForInTheRlActorsShape) {
  msg::SgdChildRequest asked;
  asked.request_id(6);
  asked.child_actor_id(100);
  msg::ActorWeights child;
  child.request_id(6);
  child.actor_id(100);
  child.layer_sizes({11, 64, 3});
  EXPECT_EQ(SgdChildMismatch(asked, {11, 64, 3}, child), "");
  EXPECT_EQ(SgdChildMismatch(asked, {}, child), "");
  EXPECT_NE(SgdChildMismatch(asked, {11, 256, 256, 3}, child), "");
  child.actor_id(101);
  EXPECT_NE(SgdChildMismatch(asked, {11, 64, 3}, child).find("child 101, asked for 100"), std::string::npos);
}

}  // namespace
}  // namespace lcerl::coordinator
