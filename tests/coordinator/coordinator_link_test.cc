// CoordinatorLink (coordinator/coordinator_link.h) over real Fast DDS participants on one host: a task waits for a
// worker, goes to it with its id, comes back through TakeResult; a failed task ends every wait naming it; a
// stop ends a wait; the learner's endpoints and first actor make the peers ready. The "worker" and "learner" here
// are plain participants of this test process. Each TEST runs in its own process (ctest), as a RoleProcess must.
#include "coordinator/coordinator_link.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "common/dds/demo_samples.h"
#include "common/dds/participant.h"
#include "common/dds/typed_topic.h"
#include "coordinator/run_metrics.h"
#include "coordinator/service_report.h"

namespace lcerl::coordinator {
namespace {

using namespace std::chrono_literals;

std::unique_ptr<dds::RoleProcess> StartRole(int domain, const std::string& run) {
  std::vector<std::string> args = {"lcerl-coordinator", "--domain", std::to_string(domain), "--set",
                                   "run_id=" + run, "--log-level", "warn"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  int exit_code = 0;
  auto role = dds::RoleProcess::Start("coordinator", "link test", static_cast<int>(argv.size()), argv.data(),
                                      &exit_code);
  EXPECT_NE(role, nullptr) << "exit code " << exit_code;
  return role;
}

std::unique_ptr<dds::Participant> Join(int domain) {
  dds::ParticipantOptions options;
  options.domain = domain;
  options.role = "test";
  auto p = dds::Participant::Create(options);
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  return p.ok() ? std::move(*p) : nullptr;
}

// A rollout worker reduced to its topics: heartbeats, the tasks it receives, results it writes.
struct FakeWorker {
  std::string id = "host-42";
  std::string run;
  std::unique_ptr<dds::TopicWriter<msg::WorkerStatus>> status;
  std::unique_ptr<dds::TopicWriter<msg::TaskResult>> results;
  std::unique_ptr<dds::TopicReader<msg::Task>> tasks;
  std::mutex mu;
  std::vector<msg::Task> received;

  void Open(dds::Participant& p) {
    auto s = dds::TopicWriter<msg::WorkerStatus>::Create(p, dds::TopicId::kWorkerStatus);
    auto r = dds::TopicWriter<msg::TaskResult>::Create(p, dds::TopicId::kTaskResults);
    auto t = dds::TopicReader<msg::Task>::Create(p, dds::TopicId::kTasks, run, [this](const msg::Task& m) {
      std::lock_guard<std::mutex> lock(mu);
      received.push_back(m);
    });
    ASSERT_TRUE(s.ok() && r.ok() && t.ok());
    status = std::move(*s);
    results = std::move(*r);
    tasks = std::move(*t);
  }
  void Beat(uint32_t running = 0, uint64_t done = 0) {
    msg::WorkerStatus m;
    m.run_id(run);
    m.worker_id(id);
    m.host("host");
    m.tasks_running(running);
    m.tasks_done(done);
    ASSERT_TRUE(status->Write(m).ok());
  }
  size_t count() {
    std::lock_guard<std::mutex> lock(mu);
    return received.size();
  }
  msg::Task first() {
    std::lock_guard<std::mutex> lock(mu);
    return received.at(0);
  }
  void Answer(uint64_t task, bool ok, double fitness, const std::string& error = "") {
    msg::TaskResult m = dds::DemoTaskResult(run, task);
    m.task_id(task);
    m.worker_id(id);
    m.ok(ok);
    m.error(error);
    m.fitness(fitness);
    ASSERT_TRUE(results->Write(m).ok());
  }
};

// Repeats act every 100 ms until done() holds (true) or 10 s pass (false): status samples and a learner's actor
// are published periodically, and one written before discovery completed is lost.
bool RepeatUntil(const std::function<void()>& act, const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  for (; std::chrono::steady_clock::now() < deadline; std::this_thread::sleep_for(100ms)) {
    act();
    if (done()) return true;
  }
  return false;
}

// A task that passes the workers' validation (a reader drops a malformed one): the demo sample, with this id.
msg::Task NewTask(const std::string& run, uint64_t id) {
  msg::Task t = dds::DemoTask(run, id);
  t.task_id(id);
  t.worker_id("");
  return t;
}

TEST(CoordinatorLink, ATaskWaitsForAWorkerGoesToItAndItsResultComesBack) {
  auto role = StartRole(195, "test-link-" + std::to_string(getpid()));
  ASSERT_NE(role, nullptr);
  const std::string run = role->run_id();  // what the role made of --set run_id
  ServiceMetrics metrics;
  auto link = CoordinatorLink::Create(*role, {}, &metrics);
  ASSERT_TRUE(link.ok()) << link.status().ToString();
  auto peer = Join(195);
  FakeWorker worker;
  worker.run = run;
  worker.Open(*peer);

  (*link)->Submit(NewTask(run, 7));
  EXPECT_FALSE((*link)->ResultReady(7));
  // No worker has beaten yet: nothing is sent, whatever the matching.
  ASSERT_TRUE(dds::WaitUntil([&] { return worker.tasks->matched_writers() > 0; }, 10s));
  EXPECT_EQ(worker.count(), 0u);
  int idle_calls = 0;
  (*link)->SetIdleHook([&] { ++idle_calls; });
  // Await keeps dispatching: a heartbeat makes the worker live, the queued task goes out under its id.
  ASSERT_TRUE((*link)->Await([&] {
    worker.Beat();  // the condition runs on this thread, every 50 ms or so: a worker's periodic heartbeat
    return worker.count() > 0;
  }).ok());
  const msg::Task sent = worker.first();
  EXPECT_EQ(sent.task_id(), 7u);
  EXPECT_EQ(sent.worker_id(), worker.id);
  EXPECT_GT(sent.publish_time_ns(), 0);
  // A result for a task the link does not know is ignored; the task's own completes it.
  worker.Answer(99, true, -1.0);
  worker.Answer(7, true, 123.5);
  msg::TaskResult result;
  ASSERT_TRUE((*link)->TakeResult(7, &result).ok());
  EXPECT_EQ(result.fitness(), 123.5);
  EXPECT_FALSE((*link)->ResultReady(7));  // taken: forgotten
  EXPECT_FALSE((*link)->ResultReady(99));
  EXPECT_GT(idle_calls, 0);
  ServiceReport report;
  (*link)->FillDelivery(&report);
  ASSERT_EQ(report.workers.count(worker.id), 1u);
  EXPECT_EQ(report.workers[worker.id].results, 1u);
}

TEST(CoordinatorLink, AFailedTaskEndsEveryWaitNamingTheTaskAndTheWorker) {
  auto role = StartRole(196, "test-link-" + std::to_string(getpid()));
  ASSERT_NE(role, nullptr);
  const std::string run = role->run_id();  // what the role made of --set run_id
  ServiceMetrics metrics;
  auto link = CoordinatorLink::Create(*role, {}, &metrics);
  ASSERT_TRUE(link.ok()) << link.status().ToString();
  auto peer = Join(196);
  FakeWorker worker;
  worker.run = run;
  worker.Open(*peer);
  (*link)->Submit(NewTask(run, 3));
  ASSERT_TRUE((*link)->Await([&] {
    worker.Beat();
    return worker.count() > 0;
  }).ok());
  worker.Answer(3, false, 0, "the actor has 5 parameters, the task's shape needs 7");
  msg::TaskResult result;
  const Status taken = (*link)->TakeResult(3, &result);
  ASSERT_FALSE(taken.ok());
  EXPECT_EQ(taken.code(), Status::Code::kInternal);
  EXPECT_NE(taken.message().find("task 3 failed on host-42"), std::string::npos) << taken.message();
  EXPECT_NE(taken.message().find("5 parameters"), std::string::npos) << taken.message();
  // Every later wait too, even one whose condition holds.
  EXPECT_FALSE((*link)->Await([] { return true; }).ok());
}

TEST(CoordinatorLink, AStopEndsAWaitAndPeersAreReadyOnlyWithTheLearnerAndAWorker) {
  auto role = StartRole(197, "test-link-" + std::to_string(getpid()));
  ASSERT_NE(role, nullptr);
  const std::string run = role->run_id();  // what the role made of --set run_id
  ServiceMetrics metrics;
  auto link = CoordinatorLink::Create(*role, {}, &metrics);
  ASSERT_TRUE(link.ok()) << link.status().ToString();
  auto peer = Join(197);
  EXPECT_FALSE((*link)->PeersReady());

  // The learner's endpoints: readers of commands and requests, writers of reports, replies and actors.
  auto commands = dds::TopicReader<msg::LearnerCommand>::Create(*peer, dds::TopicId::kLearnerCommands, run,
                                                                [](const msg::LearnerCommand&) {});
  auto states = dds::TopicReader<msg::StateSampleRequest>::Create(*peer, dds::TopicId::kStateRequests, run,
                                                                  [](const msg::StateSampleRequest&) {});
  auto sgd = dds::TopicReader<msg::SgdChildRequest>::Create(*peer, dds::TopicId::kSgdRequests, run,
                                                            [](const msg::SgdChildRequest&) {});
  auto reports = dds::TopicWriter<msg::LearnerReport>::Create(*peer, dds::TopicId::kLearnerReports);
  auto replies = dds::TopicWriter<msg::StateSampleReply>::Create(*peer, dds::TopicId::kStateReplies);
  auto actors = dds::TopicWriter<msg::ActorWeights>::Create(*peer, dds::TopicId::kActors);
  auto weights = dds::TopicWriter<msg::ActorWeights>::Create(*peer, dds::TopicId::kWeights);
  ASSERT_TRUE(commands.ok() && states.ok() && sgd.ok() && reports.ok() && replies.ok() && actors.ok() && weights.ok());
  msg::ActorWeights actor = dds::DemoActorWeights(run, 4);
  actor.version(4);
  actor.request_id(0);
  ASSERT_TRUE(RepeatUntil([&] { (void)(*weights)->Write(actor); },
                          [&] { return (*link)->LatestWeightsVersion() == std::optional<uint64_t>(4); }));
  EXPECT_FALSE((*link)->PeersReady()) << "no worker yet";
  FakeWorker worker;
  worker.run = run;
  worker.Open(*peer);
  EXPECT_TRUE(RepeatUntil([&] { worker.Beat(); }, [&] { return (*link)->PeersReady(); }));

  std::atomic<bool> waiting{false};
  std::thread stopper([&] {
    while (!waiting) std::this_thread::sleep_for(1ms);
    role->RequestStop();
  });
  const Status s = (*link)->Await([&] {
    waiting = true;
    return false;  // never: only the stop ends this wait
  });
  stopper.join();
  EXPECT_EQ(s.code(), Status::Code::kUnavailable) << s.ToString();
}

}  // namespace
}  // namespace lcerl::coordinator
