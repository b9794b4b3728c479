// Real Fast DDS over SHM/UDP loopback: topics round-trip between processes, the transition stream is lossless
// and ordered, weights reach late joiners, malformed and foreign samples are dropped and counted, and
// lcerl-topics decodes another process's samples. Each test uses its own domain id and run id.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>

#include "common/dds/demo_samples.h"
#include "common/dds/typed_topic.h"
#include "common/dds/vocabulary.h"
#include "tests/support/paths.h"
#include "tests/support/subprocess.h"

namespace lcerl::dds {
namespace {

using namespace std::chrono_literals;
using testing::BinPath;
using testing::Subprocess;

std::string UniqueRunId(const std::string& name) { return "test-" + name + "-" + std::to_string(getpid()); }

std::unique_ptr<Participant> Join(int domain) {
  ParticipantOptions options;
  options.domain = domain;
  options.role = "test";
  auto p = Participant::Create(options);
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  return p.ok() ? std::move(*p) : nullptr;
}

// Collects received samples of one type, thread-safely.
template <typename Msg>
struct Collector {
  std::mutex mu;
  std::vector<Msg> samples;
  std::unique_ptr<TopicReader<Msg>> reader;
  void Open(Participant& participant, TopicId id, const std::string& run_id) {
    auto r = TopicReader<Msg>::Create(participant, id, run_id, [this](const Msg& m) {
      std::lock_guard<std::mutex> lock(mu);
      if (samples.size() < 64) samples.push_back(m);
    });
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    reader = std::move(*r);
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mu);
    return samples.size();
  }
};

TEST(DdsTest, EveryTopicTypeRoundTripsBetweenProcesses) {
  const int domain = 161;
  const std::string run = UniqueRunId("roundtrip");
  auto participant = Join(domain);
  ASSERT_NE(participant, nullptr);
  Collector<msg::ActorWeights> weights, actors;
  Collector<msg::TransitionBatch> transitions;
  Collector<msg::Task> tasks;
  Collector<msg::TaskResult> results;
  Collector<msg::StateSampleRequest> state_requests;
  Collector<msg::StateSampleReply> state_replies;
  Collector<msg::SgdChildRequest> sgd_requests;
  Collector<msg::LearnerCommand> learner_commands;
  Collector<msg::LearnerReport> learner_reports;
  Collector<msg::RunControl> control;
  Collector<msg::LearnerStatus> learner_status;
  Collector<msg::WorkerStatus> worker_status;
  Collector<msg::CoordinatorStatus> coordinator_status;
  weights.Open(*participant, TopicId::kWeights, run);
  actors.Open(*participant, TopicId::kActors, run);
  transitions.Open(*participant, TopicId::kTransitions, run);
  tasks.Open(*participant, TopicId::kTasks, run);
  results.Open(*participant, TopicId::kTaskResults, run);
  state_requests.Open(*participant, TopicId::kStateRequests, run);
  state_replies.Open(*participant, TopicId::kStateReplies, run);
  sgd_requests.Open(*participant, TopicId::kSgdRequests, run);
  learner_commands.Open(*participant, TopicId::kLearnerCommands, run);
  learner_reports.Open(*participant, TopicId::kLearnerReports, run);
  control.Open(*participant, TopicId::kControl, run);
  learner_status.Open(*participant, TopicId::kLearnerStatus, run);
  worker_status.Open(*participant, TopicId::kWorkerStatus, run);
  coordinator_status.Open(*participant, TopicId::kCoordinatorStatus, run);
  // A topic added to the table without a check here fails this line: every topic must round-trip.
  ASSERT_EQ(AllTopics().size(), 14u) << "a new topic needs its Collector in this test";

  Subprocess publisher({BinPath("lcerl-topics"), "demo-publish", "--domain", std::to_string(domain), "--run-id", run,
                        "--count", "20", "--rate", "20", "--wait-readers", "1", "--log-level", "warn"});
  ASSERT_TRUE(publisher.started());
  const bool all = WaitUntil(
      [&] {
        return weights.size() && actors.size() && transitions.size() && tasks.size() && results.size() &&
               state_requests.size() && state_replies.size() && sgd_requests.size() && learner_commands.size() && learner_reports.size() &&
               control.size() &&
               learner_status.size() && worker_status.size() && coordinator_status.size();
      },
      30s);
  ASSERT_TRUE(all) << "not every topic delivered a sample";
  EXPECT_EQ(publisher.Wait(), 0);

  // Each sample equals what the generator makes for its index: field by field, arrays included.
  for (const auto& m : weights.samples) {
    EXPECT_EQ(m, DemoActorWeights(run, m.version()));
    EXPECT_EQ(Checksum(m.parameters()), Checksum(DemoActorWeights(run, m.version()).parameters()));
    EXPECT_EQ(m.parameters().size(), 71942u);  // 17-256-256-6: 288 KB on the wire
  }
  for (const auto& m : actors.samples) {
    EXPECT_EQ(m, DemoActorWeights(run, m.actor_id(), {376, 256, 256, 17}));  // Humanoid: 667 KB
    EXPECT_GT(m.parameters().size() * sizeof(float), 600000u);
  }
  for (const auto& m : transitions.samples) EXPECT_EQ(m, DemoTransitionBatch(run, m.sequence_number()));
  for (const auto& m : tasks.samples) EXPECT_EQ(m, DemoTask(run, m.task_id() - 1));
  for (const auto& m : results.samples) EXPECT_EQ(m, DemoTaskResult(run, m.task_id() - 1));
  for (const auto& m : state_requests.samples) EXPECT_EQ(m, DemoStateSampleRequest(run, m.request_id() - 1));
  for (const auto& m : state_replies.samples) EXPECT_EQ(m, DemoStateSampleReply(run, m.request_id() - 1));
  for (const auto& m : sgd_requests.samples) EXPECT_EQ(m, DemoSgdChildRequest(run, m.request_id() - 1));
  for (const auto& m : learner_commands.samples) EXPECT_EQ(m, DemoLearnerCommand(run, m.command_id() - 1));
  for (const auto& m : learner_reports.samples) EXPECT_EQ(m, DemoLearnerReport(run, m.command_id() - 1));
  for (const auto& m : control.samples) EXPECT_EQ(m, DemoRunControl(run, m.command_id() - 1));
  for (const auto& m : learner_status.samples) EXPECT_EQ(m, DemoLearnerStatus(run, m.actor_version()));
  for (const auto& m : worker_status.samples) EXPECT_EQ(m, DemoWorkerStatus(run, m.tasks_done()));
  for (const auto& m : coordinator_status.samples) EXPECT_EQ(m, DemoCoordinatorStatus(run, m.generation()));
}

TEST(DdsTest, HundredThousandTransitionsArriveCompleteAndInOrder) {
  const int domain = 162;
  const std::string run = UniqueRunId("stream");
  const int batches = 1563, batch = 64;  // 100,032 transitions
  auto participant = Join(domain);
  ASSERT_NE(participant, nullptr);
  std::atomic<uint64_t> next_sequence{0}, transitions{0}, out_of_order{0}, corrupted{0};
  auto reader = TopicReader<msg::TransitionBatch>::Create(
      *participant, TopicId::kTransitions, run, [&](const msg::TransitionBatch& m) {
        if (m.sequence_number() != next_sequence.load()) ++out_of_order;
        next_sequence = m.sequence_number() + 1;
        if (Checksum(m.obs()) != Checksum(DemoTransitionBatch(run, m.sequence_number(), batch).obs())) ++corrupted;
        transitions += m.count();
      });
  ASSERT_TRUE(reader.ok());
  Subprocess publisher({BinPath("lcerl-topics"), "demo-publish", "--domain", std::to_string(domain), "--run-id", run,
                        "--topic", "lcerl/transitions", "--count", std::to_string(batches), "--batch",
                        std::to_string(batch), "--rate", "0", "--wait-readers", "1", "--log-level", "warn"});
  ASSERT_TRUE(publisher.started());
  EXPECT_TRUE(WaitUntil([&] { return next_sequence.load() == static_cast<uint64_t>(batches); }, 90s));
  EXPECT_EQ(publisher.Wait(), 0);
  EXPECT_EQ(transitions.load(), static_cast<uint64_t>(batches) * batch);
  EXPECT_EQ(out_of_order.load(), 0u);
  EXPECT_EQ(corrupted.load(), 0u);
  EXPECT_EQ((*reader)->rejected_malformed(), 0u);
}

TEST(DdsTest, LateJoiningReaderGetsTheCurrentWeights) {
  const int domain = 163;
  const std::string run = UniqueRunId("late");
  auto learner = Join(domain);
  ASSERT_NE(learner, nullptr);
  auto writer = TopicWriter<msg::ActorWeights>::Create(*learner, TopicId::kWeights);
  ASSERT_TRUE(writer.ok());
  for (uint64_t v = 0; v < 3; ++v) ASSERT_TRUE((*writer)->Write(DemoActorWeights(run, v)).ok());

  auto worker = Join(domain);  // a second participant, joining after the writes
  ASSERT_NE(worker, nullptr);
  Collector<msg::ActorWeights> received;
  received.Open(*worker, TopicId::kWeights, run);
  ASSERT_TRUE(WaitUntil([&] { return received.size() >= 1; }, 10s));
  // One writer's samples arrive in order: once a newer one is here, anything older would have come before it.
  ASSERT_TRUE((*writer)->Write(DemoActorWeights(run, 3)).ok());
  ASSERT_TRUE(WaitUntil([&] {
    std::lock_guard<std::mutex> lock(received.mu);
    return !received.samples.empty() && received.samples.back().version() == 3;
  }, 10s));
  std::lock_guard<std::mutex> lock(received.mu);
  ASSERT_EQ(received.samples.size(), 2u) << "keep-last 1: only the current actor, then the new one";
  EXPECT_EQ(received.samples[0].version(), 2u);
  EXPECT_EQ(received.samples[0], DemoActorWeights(run, 2));
}

TEST(DdsTest, MalformedAndForeignSamplesAreRejectedAndCounted) {
  const int domain = 164;
  const std::string run = UniqueRunId("malformed");
  auto worker = Join(domain), learner = Join(domain);
  ASSERT_NE(worker, nullptr);
  ASSERT_NE(learner, nullptr);
  std::vector<uint64_t> accepted;
  std::mutex mu;
  auto reader = TopicReader<msg::TransitionBatch>::Create(*learner, TopicId::kTransitions, run,
                                                          [&](const msg::TransitionBatch& m) {
                                                            std::lock_guard<std::mutex> lock(mu);
                                                            accepted.push_back(m.sequence_number());
                                                          });
  auto weights_reader =
      TopicReader<msg::ActorWeights>::Create(*learner, TopicId::kWeights, run, [](const msg::ActorWeights&) {});
  ASSERT_TRUE(reader.ok() && weights_reader.ok());
  auto writer = TopicWriter<msg::TransitionBatch>::Create(*worker, TopicId::kTransitions);
  auto weights_writer = TopicWriter<msg::ActorWeights>::Create(*worker, TopicId::kWeights);
  ASSERT_TRUE(writer.ok() && weights_writer.ok());
  ASSERT_TRUE((*writer)->WaitForReaders(1, 10s));
  ASSERT_TRUE((*weights_writer)->WaitForReaders(1, 10s));

  auto wrong_obs = DemoTransitionBatch(run, 10, 8);
  wrong_obs.obs().pop_back();
  auto nan_reward = DemoTransitionBatch(run, 11, 8);
  nan_reward.rewards()[3] = std::nanf("");
  auto wrong_flags = DemoTransitionBatch(run, 12, 8);
  wrong_flags.truncated().push_back(false);
  auto other_run = DemoTransitionBatch(run + "-other", 13, 8);
  for (const auto& m : {DemoTransitionBatch(run, 0, 8), wrong_obs, nan_reward, wrong_flags, other_run,
                        DemoTransitionBatch(run, 1, 8)})
    ASSERT_TRUE((*writer)->Write(m).ok());
  auto bad_weights = DemoActorWeights(run, 5, {4, 8, 2});
  bad_weights.layer_sizes({4, 8, 3});  // parameter count no longer matches the shape
  ASSERT_TRUE((*weights_writer)->Write(bad_weights).ok());
  ASSERT_TRUE((*writer)->WaitForAcknowledgments(10s));
  ASSERT_TRUE(WaitUntil([&] { return (*weights_reader)->rejected_malformed() == 1; }, 10s));
  ASSERT_TRUE(WaitUntil([&] { return (*reader)->accepted() == 2; }, 10s));
  EXPECT_EQ((*reader)->rejected_malformed(), 3u);
  EXPECT_EQ((*reader)->rejected_other_run(), 1u);
  std::lock_guard<std::mutex> lock(mu);
  EXPECT_EQ(accepted, (std::vector<uint64_t>{0, 1}));
  EXPECT_EQ((*weights_reader)->accepted(), 0u);
}

// The first JSON line that lcerl-topics prints for these arguments.
std::string FirstLine(std::vector<std::string> argv) {
  Subprocess tool(std::move(argv));
  EXPECT_TRUE(tool.started());
  return tool.ReadLine(20s).value_or("");
}

TEST(DdsTest, TopicsEchoDecodesSamplesOfAnotherProcess) {
  const int domain = 165;
  const std::string run = UniqueRunId("echo");
  const std::string d = std::to_string(domain);
  Subprocess publisher({BinPath("lcerl-topics"), "demo-publish", "--domain", d, "--run-id", run, "--rate", "20",
                        "--log-level", "warn"});
  ASSERT_TRUE(publisher.started());
  const std::string status = FirstLine({BinPath("lcerl-topics"), "echo", "lcerl/status/learner", "--domain", d,
                                        "--count", "1", "--log-level", "warn"});
  EXPECT_NE(status.find("\"run_id\":\"" + run + "\""), std::string::npos) << status;
  EXPECT_NE(status.find("\"process_id\":\"demo-learner\""), std::string::npos) << status;
  EXPECT_NE(status.find("\"critic_loss\":0.25"), std::string::npos) << status;
  EXPECT_NE(status.find("\"mean_q\":42.5"), std::string::npos) << status;

  const std::string weights =
      FirstLine({BinPath("lcerl-topics"), "echo", "lcerl/weights", "--domain", d, "--count", "1", "--log-level", "warn"});
  EXPECT_NE(weights.find("\"origin\":\"SYNTHETIC\""), std::string::npos) << weights;
  EXPECT_NE(weights.find("\"layer_sizes\":[17,256,256,6]"), std::string::npos) << weights;
  EXPECT_NE(weights.find("\"parameters\":{\"len\":71942,"), std::string::npos) << weights;
  // For people, floats are rounded to 6 significant digits; --json gives every digit (floats: 9), for scripts.
  const auto significant_digits_of_min = [](const std::string& line) {
    const size_t at = line.find("\"min\":") + 6;
    const std::string number = line.substr(at, line.find_first_of(",}", at) - at);
    const std::string mantissa = number.substr(0, number.find_first_of("eE"));
    const size_t first = mantissa.find_first_of("123456789");
    size_t digits = 0;
    for (size_t i = first; i < mantissa.size(); ++i) digits += std::isdigit(static_cast<unsigned char>(mantissa[i])) != 0;
    return digits;
  };
  EXPECT_LE(significant_digits_of_min(weights), 6u) << weights;
  const std::string exact = FirstLine({BinPath("lcerl-topics"), "echo", "lcerl/weights", "--json", "--domain", d,
                                       "--count", "1", "--log-level", "warn"});
  EXPECT_GT(significant_digits_of_min(exact), 6u) << exact;
  EXPECT_NE(exact.find("\"layer_sizes\":[17,256,256,6]"), std::string::npos) << "integers are whole either way";

  const std::string control = FirstLine({BinPath("lcerl-topics"), "echo", "lcerl/control", "--domain", d, "--count",
                                         "1", "--full", "--log-level", "warn"});
  EXPECT_NE(control.find("\"command\":\"CHECKPOINT\""), std::string::npos) << control;

  // 5 s of discovery: with 2 s the demo participant was missed once in 3 runs beside two busy processes.
  const std::string listed = FirstLine({BinPath("lcerl-topics"), "list", "--domain", d, "--json", "--seconds", "5",
                                        "--log-level", "warn"});
  EXPECT_NE(listed.find("\"role\":\"demo\""), std::string::npos) << listed;
}

TEST(DdsTest, TopicsCommandsRejectBadUsageWithExitCode2) {
  Subprocess unknown({BinPath("lcerl-topics"), "frobnicate"});
  EXPECT_EQ(unknown.Wait(), 2);
  Subprocess bad_flag({BinPath("lcerl-topics"), "echo", "lcerl/weights", "--count", "many"});
  EXPECT_EQ(bad_flag.Wait(), 2);
  Subprocess missing_topic({BinPath("lcerl-topics"), "hz"});
  EXPECT_EQ(missing_topic.Wait(), 2);
}

}  // namespace
}  // namespace lcerl::dds

namespace lcerl::dds {
namespace {

TEST(RoleProcessTest, RoleJoinsPublishesStatusAndStopsOnRunControl) {
  const int domain = 166;
  const std::string run = UniqueRunId("role");
  Subprocess worker({BinPath("lcerl-worker"), "--domain", std::to_string(domain), "--set", "run_id=" + run,
                     "--log-level", "warn"});
  ASSERT_TRUE(worker.started());
  auto participant = Join(domain);
  ASSERT_NE(participant, nullptr);
  Collector<msg::WorkerStatus> heartbeats;
  heartbeats.Open(*participant, TopicId::kWorkerStatus, run);
  ASSERT_TRUE(WaitUntil([&] { return heartbeats.size() >= 1; }, 15s)) << "no heartbeat from the worker";
  auto control = TopicWriter<msg::RunControl>::Create(*participant, TopicId::kControl);
  ASSERT_TRUE(control.ok());
  ASSERT_TRUE((*control)->WaitForReaders(1, 10s));
  msg::RunControl other = DemoRunControl(run + "-other", 0);
  other.command(std::string(control::kStop));
  ASSERT_TRUE((*control)->Write(other).ok());  // another run's STOP must be ignored
  ASSERT_TRUE((*control)->WaitForAcknowledgments(10s)) << "the worker did not receive the foreign STOP";
  // A worker that took it would stop beating: two more beats after it had the sample show it did not.
  const size_t before = heartbeats.size();
  ASSERT_TRUE(WaitUntil([&] { return heartbeats.size() >= before + 2; }, 10s)) << "a foreign STOP stopped the worker";
  msg::RunControl stop = DemoRunControl(run, 1);
  stop.command(std::string(control::kStop));
  ASSERT_TRUE((*control)->Write(stop).ok());
  EXPECT_EQ(worker.Wait(), 0);
}

TEST(RoleProcessTest, InvalidConfigExitsWithCode2) {
  Subprocess learner({BinPath("lcerl-learner"), "--set", "lcerl.clusters=99"});
  EXPECT_EQ(learner.Wait(), 2);
  Subprocess coordinator({BinPath("lcerl-coordinator"), "--config", "/nonexistent.pbtxt"});
  EXPECT_EQ(coordinator.Wait(), 2);
}

}  // namespace
}  // namespace lcerl::dds
