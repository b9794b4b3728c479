// CoordinatorLink (coordinator/coordinator_link.h) over real Fast DDS participants on one host: a task waits for a
// worker, goes to it with its id, comes back through TakeResult; a failed task ends every wait naming it; a
// stop ends a wait; the learner's endpoints and first actor make the peers ready; answers to nothing asked and a
// result from a worker the task never went to are dropped and counted. The "worker" and "learner" here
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
#include "common/dds/vocabulary.h"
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
    m.transition_readers(1);  // as a worker whose transitions reach a learner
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

// The learner reduced to its topics: readers of commands and requests (ignored), writers of reports, replies,
// actors (SGD children) and weights.
struct FakeLearner {
  std::unique_ptr<dds::TopicReader<msg::LearnerCommand>> commands;
  std::unique_ptr<dds::TopicReader<msg::StateSampleRequest>> states;
  std::unique_ptr<dds::TopicReader<msg::SgdChildRequest>> sgd;
  std::unique_ptr<dds::TopicWriter<msg::LearnerReport>> reports;
  std::unique_ptr<dds::TopicWriter<msg::StateSampleReply>> replies;
  std::unique_ptr<dds::TopicWriter<msg::ActorWeights>> actors, weights;

  void Open(dds::Participant& p, const std::string& run) {
    auto c = dds::TopicReader<msg::LearnerCommand>::Create(p, dds::TopicId::kLearnerCommands, run,
                                                           [](const msg::LearnerCommand&) {});
    auto st = dds::TopicReader<msg::StateSampleRequest>::Create(p, dds::TopicId::kStateRequests, run,
                                                                [](const msg::StateSampleRequest&) {});
    auto sg = dds::TopicReader<msg::SgdChildRequest>::Create(p, dds::TopicId::kSgdRequests, run,
                                                             [](const msg::SgdChildRequest&) {});
    auto rep = dds::TopicWriter<msg::LearnerReport>::Create(p, dds::TopicId::kLearnerReports);
    auto rpl = dds::TopicWriter<msg::StateSampleReply>::Create(p, dds::TopicId::kStateReplies);
    auto a = dds::TopicWriter<msg::ActorWeights>::Create(p, dds::TopicId::kActors);
    auto w = dds::TopicWriter<msg::ActorWeights>::Create(p, dds::TopicId::kWeights);
    ASSERT_TRUE(c.ok() && st.ok() && sg.ok() && rep.ok() && rpl.ok() && a.ok() && w.ok());
    commands = std::move(*c);
    states = std::move(*st);
    sgd = std::move(*sg);
    reports = std::move(*rep);
    replies = std::move(*rpl);
    actors = std::move(*a);
    weights = std::move(*w);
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

  FakeLearner learner;
  learner.Open(*peer, run);
  msg::ActorWeights actor = dds::DemoActorWeights(run, 4);
  actor.version(4);
  actor.request_id(0);
  ASSERT_TRUE(RepeatUntil([&] { (void)learner.weights->Write(actor); },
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


// Samples under the run's id that answer nothing the link asked (a process writing under a live run's id:
// lcerl-topics demo-publish, a stale process) are dropped and counted; the real answers still come through.
TEST(CoordinatorLink, AnswersToNothingAskedAreDroppedAndCountedAndTheRealAnswersKept) {
  auto role = StartRole(198, "test-link-" + std::to_string(getpid()));
  ASSERT_NE(role, nullptr);
  const std::string run = role->run_id();
  ServiceMetrics metrics;
  auto link = CoordinatorLink::Create(*role, {}, &metrics);
  ASSERT_TRUE(link.ok()) << link.status().ToString();
  auto peer = Join(198);
  FakeLearner learner;
  learner.Open(*peer, run);
  auto& reports = learner.reports;
  auto& replies = learner.replies;
  auto& actors = learner.actors;
  ASSERT_TRUE(reports->WaitForReaders(1, 10s) && replies->WaitForReaders(1, 10s) && actors->WaitForReaders(1, 10s));

  msg::LearnerCommand episode;
  episode.run_id(run);
  episode.command_id(1);
  episode.kind(std::string(dds::learner_command::kRlEpisode));
  (*link)->Send(episode);
  msg::LearnerReport report = dds::DemoLearnerReport(run, 0);  // command 1, j = 25,000, three elites
  report.elite_steps({});
  report.counted_steps(2'000'000);  // past the default budget of 1M
  ASSERT_TRUE(reports->Write(report).ok());
  report.counted_steps(1001);  // more than one 1000-step episode adds
  ASSERT_TRUE(reports->Write(report).ok());
  report.command_id(9);  // a command never sent
  report.counted_steps(1000);
  ASSERT_TRUE(reports->Write(report).ok());
  report.command_id(1);
  report.counted_steps(640);  // the real one
  ASSERT_TRUE(reports->Write(report).ok());
  msg::LearnerReport taken;
  ASSERT_TRUE((*link)->TakeReport(1, &taken).ok());
  EXPECT_EQ(taken.counted_steps(), 640u);

  msg::StateSampleRequest request;
  request.run_id(run);
  request.request_id(5);
  request.source(std::string(dds::state_source::kReplay));
  request.count(128);
  request.stream("cluster-states");
  (*link)->Send(request, /*obs_dim=*/11);
  msg::StateSampleReply reply = dds::DemoStateSampleReply(run, 4);  // request 5: 1024 states of width 17
  ASSERT_TRUE(replies->Write(reply).ok());
  reply.count(128);
  reply.states(std::vector<float>(128 * 17, 0.5f));  // the right count, the wrong width
  ASSERT_TRUE(replies->Write(reply).ok());
  reply.obs_dim(11);
  reply.states(std::vector<float>(128 * 11, 0.25f));
  ASSERT_TRUE(replies->Write(reply).ok());
  msg::StateSampleReply states_taken;
  ASSERT_TRUE((*link)->Await([&] { return (*link)->TakeStateReply(5, &states_taken); }).ok());
  EXPECT_EQ(states_taken.obs_dim(), 11u);
  EXPECT_EQ(states_taken.states().size(), 128u * 11);

  msg::SgdChildRequest child_request;
  child_request.run_id(run);
  child_request.request_id(6);
  child_request.child_actor_id(100);
  child_request.steps(10);
  (*link)->Send(child_request);
  msg::ActorWeights child = dds::DemoActorWeights(run, 101);  // another child id
  child.request_id(6);
  ASSERT_TRUE(actors->Write(child).ok());
  child.actor_id(100);
  ASSERT_TRUE(actors->Write(child).ok());
  msg::ActorWeights child_taken;
  ASSERT_TRUE((*link)->Await([&] { return (*link)->TakeSgdChild(6, &child_taken); }).ok());
  EXPECT_EQ(child_taken.actor_id(), 100u);
  // Answered and taken: the same answer again answers nothing.
  ASSERT_TRUE(actors->Write(child).ok());
  ASSERT_TRUE(reports->Write(report).ok());

  ServiceReport delivery;
  ASSERT_TRUE(dds::WaitUntil([&] {
    (*link)->FillDelivery(&delivery);
    return delivery.foreign_samples_dropped >= 8;
  }, 10s)) << delivery.foreign_samples_dropped;
  EXPECT_EQ(delivery.foreign_samples_dropped, 8u) << "3 reports, 2 replies, 1 child, then a child and a report again";
}

// A task result from a worker the task never went to is refused; the assigned worker's completes the task.
TEST(CoordinatorLink, AResultFromAnotherWorkerThanTheTasksIsRefused) {
  auto role = StartRole(189, "test-link-" + std::to_string(getpid()));
  ASSERT_NE(role, nullptr);
  const std::string run = role->run_id();
  ServiceMetrics metrics;
  auto link = CoordinatorLink::Create(*role, {}, &metrics);
  ASSERT_TRUE(link.ok()) << link.status().ToString();
  auto peer = Join(189);
  FakeWorker worker;
  worker.run = run;
  worker.Open(*peer);
  FakeWorker stranger;  // writes results only, under the run's id
  stranger.id = "demo";
  stranger.run = run;
  stranger.Open(*peer);
  (*link)->Submit(NewTask(run, 3));
  ASSERT_TRUE((*link)->Await([&] {
    worker.Beat();
    return worker.count() > 0;
  }).ok());
  stranger.Answer(3, true, -5.0);
  ASSERT_TRUE(dds::WaitUntil([&] {
    ServiceReport r;
    (*link)->FillDelivery(&r);
    return r.results_refused == 1;
  }, 10s));
  EXPECT_FALSE((*link)->ResultReady(3));
  worker.Answer(3, true, 42.0);
  msg::TaskResult result;
  ASSERT_TRUE((*link)->TakeResult(3, &result).ok());
  EXPECT_EQ(result.fitness(), 42.0);
}

}  // namespace
}  // namespace lcerl::coordinator
