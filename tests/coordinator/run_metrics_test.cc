// ServiceMetrics (coordinator/run_metrics.h) against real files: every role's CSV and event file are read back (the
// event files with io::ReadEventFile, which checks both CRCs of every record) and checked tag by tag.
#include "coordinator/run_metrics.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "common/dds/message_types.h"
#include "common/io/event_file_reader.h"

namespace lcerl::coordinator {
namespace {

std::string RunDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/lcerl_run_metrics_" + std::to_string(getpid()) + "_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

// The one event file of a role's directory, read back (CRCs checked).
io::EventFileContents ReadRoleEvents(const std::string& run_dir, const std::string& role) {
  std::vector<std::string> files;
  std::error_code ec;  // a missing directory fails the count below
  for (const auto& e : std::filesystem::directory_iterator(run_dir + "/metrics/" + role, ec))
    files.push_back(e.path().string());
  EXPECT_EQ(files.size(), 1u) << role;
  if (files.empty()) return {};
  auto events = io::ReadEventFile(files[0]);
  EXPECT_TRUE(events.ok()) << events.status().ToString();
  if (!events.ok()) return {};
  EXPECT_EQ(events->file_version, "brain.Event:2");
  return *events;
}

struct CsvRow {
  int64_t step;
  std::string tag, value;
};
std::vector<CsvRow> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "wall_time,step,tag,value") << path;
  std::vector<CsvRow> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    for (std::string c; std::getline(cells_in, c, ',');) cells.push_back(c);
    EXPECT_EQ(cells.size(), 4u) << line;
    if (cells.size() == 4) rows.push_back({std::stoll(cells[1]), cells[2], cells[3]});
  }
  return rows;
}

// tag -> (step, value) of a role's event file; every tag of these tests occurs once per file.
std::map<std::string, std::pair<int64_t, float>> ByTag(const io::EventFileContents& events) {
  std::map<std::string, std::pair<int64_t, float>> m;
  for (const io::ScalarEvent& e : events.scalars) {
    EXPECT_EQ(m.count(e.tag), 0u) << e.tag;
    m[e.tag] = {e.step, e.value};
  }
  return m;
}

io::GenerationRecord SampleGeneration() {
  io::GenerationRecord g;
  g.generation = 3;
  g.counted_steps = 4000;
  g.counted_steps_end = 4600;
  g.f_before = 12.5;
  g.children = {{0, "dopm", true, "plus", {{0.01, 1, 20, 8}}, 20},
                {1, "sgd", false, "", {}, 5},
                {2, "dopm", true, "second_minus", {{0.01, 1, 3, 2}, {0.015, 1, 4, 11}}, 11},
                {3, "sgd", false, "", {}, 9}};
  g.archive = {{7, 1}, {0, 20}, {2, 11}, {3, 9}};
  g.assignment = {1, 0, 0, 0};
  g.elites = {0, 2};
  g.elite_returns = {30, 10};
  g.elite_steps = {400, 200};
  return g;
}

TEST(ServiceMetrics, GenerationStatisticsPerOperatorArchiveClustersElites) {
  const std::vector<io::Scalar> s = ServiceMetrics::GenerationScalars(SampleGeneration(), 2.5);
  std::map<std::string, double> m;
  for (const io::Scalar& x : s) m[x.tag] = x.value;
  EXPECT_EQ(m.size(), s.size()) << "a tag twice";
  const std::map<std::string, double> expected = {
      {"generation/index", 3},          {"generation/f_before", 12.5},      {"generation/wall_seconds", 2.5},
      {"children/dopm_fitness_mean", 15.5}, {"children/dopm_fitness_max", 20}, {"children/sgd_fitness_mean", 7},
      {"children/sgd_fitness_max", 9},  {"mutation/rounds_mean", 1.5},      {"mutation/second_round_share", 0.5},
      {"archive/size", 4},              {"archive/fitness_min", 1},         {"archive/fitness_mean", 10.25},
      {"archive/fitness_max", 20},      {"clusters/count", 2},              {"clusters/min_size", 1},
      {"clusters/max_size", 3},         {"elites/count", 2},                {"elites/return_mean", 20},
      {"elites/return_max", 30}};
  EXPECT_EQ(m, expected);

  // Without clustering (no assignment) and with the proximal ablation: no cluster tags, the operator's own name.
  io::GenerationRecord g = SampleGeneration();
  g.assignment.clear();
  for (io::ChildRecord& c : g.children)
    if (c.op == "dopm") c.op = "proximal";
  m.clear();
  for (const io::Scalar& x : ServiceMetrics::GenerationScalars(g, 1)) m[x.tag] = x.value;
  EXPECT_EQ(m.count("clusters/count"), 0u);
  EXPECT_EQ(m.count("children/dopm_fitness_mean"), 0u);
  EXPECT_EQ(m.at("children/proximal_fitness_max"), 20);
}

TEST(ServiceMetrics, EveryRoleWritesCsvAndEventsReadBackWithCrcs) {
  const std::string run = RunDir("roles");
  ServiceMetrics metrics;
  metrics.Open(run, /*worker_lease_seconds=*/30);

  io::CurveRow row;
  row.counted_steps = 2000;
  row.total_env_steps = 2600;
  row.wall_seconds = 4.25;
  row.rl_return_mean = 101.5;
  row.rl_return_std = 3;
  row.has_best_archive = true;
  row.best_archive_return_mean = 140;
  row.best_archive_return_std = 7;
  metrics.Curve(row);
  metrics.Generation(SampleGeneration(), 2.5);

  msg::LearnerStatus warmup;  // no update yet: no losses
  warmup.env_steps(500);
  warmup.buffer_size(500);
  metrics.Learner(warmup);
  msg::LearnerStatus l;
  l.env_steps(2100);
  l.updates(1101);
  l.updates_per_second(350.5);
  l.critic_loss(0.75);
  l.mean_q(42);
  l.actor_loss(-42);
  l.buffer_size(2100);
  l.busy_fraction(0.6);
  l.transitions_rejected(2);
  l.actor_version(5);
  metrics.Learner(l);

  msg::WorkerStatus a, b;
  a.worker_id("hostA-11");
  a.env_steps_per_second(1000);
  a.tasks_received(4);
  a.task_latency_p50_ms(0.5);
  a.task_latency_p99_ms(2);
  b.worker_id("odd,host/x-12");  // characters a tag may not hold
  b.env_steps_per_second(250);
  metrics.Heartbeat(a);
  metrics.Heartbeat(b);
  metrics.Workers(2100, 2);
  metrics.Close();
  EXPECT_EQ(metrics.counts().written, 6u);  // curve, generation, 2 learner, workers/alive, workers
  EXPECT_EQ(metrics.counts().dropped, 0u);
  EXPECT_EQ(metrics.counts().errors, 0u);

  // coordinator: the curve row under the reference runner's tags, the generation at its end, workers alive.
  const io::EventFileContents coordinator = ReadRoleEvents(run, "coordinator");
  EXPECT_EQ(coordinator.records, 4u);  // file_version + 3 batches
  auto c = ByTag(coordinator);
  EXPECT_EQ(c.at("eval/rl_return"), std::make_pair(int64_t{2000}, 101.5f));
  EXPECT_EQ(c.at("eval/best_archive_return"), std::make_pair(int64_t{2000}, 140.0f));
  EXPECT_EQ(c.at("eval/max_return"), std::make_pair(int64_t{2000}, 140.0f));
  EXPECT_EQ(c.at("progress/total_env_steps"), std::make_pair(int64_t{2000}, 2600.0f));
  EXPECT_EQ(c.at("children/sgd_fitness_max"), std::make_pair(int64_t{4600}, 9.0f));
  EXPECT_EQ(c.at("mutation/second_round_share"), std::make_pair(int64_t{4600}, 0.5f));
  EXPECT_EQ(c.at("workers/alive"), std::make_pair(int64_t{2100}, 2.0f));
  const std::vector<CsvRow> csv = ReadCsv(run + "/metrics/coordinator.csv");
  EXPECT_EQ(csv.size(), coordinator.scalars.size());
  EXPECT_EQ(csv[0].tag, "eval/rl_return");
  EXPECT_EQ(csv[0].value, "101.5");

  // learner: one batch per sample at its counted steps; losses only once it has updated.
  const io::EventFileContents learner = ReadRoleEvents(run, "learner");
  EXPECT_EQ(learner.records, 3u);
  std::map<std::pair<std::string, int64_t>, float> at;  // (tag, step) -> value
  int losses = 0;
  for (const io::ScalarEvent& e : learner.scalars) {
    at[{e.tag, e.step}] = e.value;
    losses += e.tag == "learner/critic_loss";
  }
  EXPECT_EQ(losses, 1);
  EXPECT_EQ(at.at({"learner/critic_loss", 2100}), 0.75f);
  EXPECT_EQ(at.at({"learner/mean_q", 2100}), 42.0f);
  EXPECT_EQ(at.at({"learner/updates_per_s", 2100}), 350.5f);
  EXPECT_EQ(at.at({"learner/busy_fraction", 2100}), 0.6f);
  EXPECT_EQ(at.at({"learner/transitions_rejected", 2100}), 2.0f);
  EXPECT_EQ(at.at({"learner/buffer_size", 500}), 500.0f);
  EXPECT_EQ(at.count({"learner/critic_loss", 500}), 0u);
  EXPECT_EQ(ReadCsv(run + "/metrics/learner.csv").size(), learner.scalars.size());

  // workers: each live worker, the sum, the worst latency; no latency for a worker that has had no task yet.
  auto w = ByTag(ReadRoleEvents(run, "workers"));
  EXPECT_EQ(w.at("workers/hostA-11/env_steps_per_s"), std::make_pair(int64_t{2100}, 1000.0f));
  EXPECT_EQ(w.at("workers/hostA-11/task_latency_p99_ms"), std::make_pair(int64_t{2100}, 2.0f));
  EXPECT_EQ(w.at("workers/odd_host_x-12/env_steps_per_s"), std::make_pair(int64_t{2100}, 250.0f));
  EXPECT_EQ(w.count("workers/odd_host_x-12/task_latency_p50_ms"), 0u);
  EXPECT_EQ(w.at("workers/env_steps_per_s"), std::make_pair(int64_t{2100}, 1250.0f));
  EXPECT_EQ(w.at("workers/worst_task_latency_p50_ms"), std::make_pair(int64_t{2100}, 0.5f));
  EXPECT_EQ(w.size(), 7u);
}

// A clock the test moves by hand, from an arbitrary start.
struct FakeClock {
  ServiceMetrics::Clock::time_point now = ServiceMetrics::Clock::time_point(std::chrono::hours(1000));
  std::function<ServiceMetrics::Clock::time_point()> fn() { return [this] { return now; }; }
};

TEST(ServiceMetrics, SilentWorkersLeaveTheSumAfterTheLease) {
  const std::string run = RunDir("lease");
  FakeClock clock;
  ServiceMetrics metrics(clock.fn());
  metrics.Open(run, /*worker_lease_seconds=*/1.0);
  msg::WorkerStatus gone, here;
  gone.worker_id("h-1");
  gone.env_steps_per_second(700);
  here.worker_id("h-2");
  here.env_steps_per_second(300);
  metrics.Heartbeat(gone);
  clock.now += std::chrono::milliseconds(1000);  // h-1's lease (1 s) runs out
  metrics.Heartbeat(here);
  metrics.Workers(10, 1);
  metrics.Close();
  auto w = ByTag(ReadRoleEvents(run, "workers"));
  EXPECT_EQ(w.count("workers/h-1/env_steps_per_s"), 0u);
  EXPECT_EQ(w.at("workers/h-2/env_steps_per_s").second, 300.0f);
  EXPECT_EQ(w.at("workers/env_steps_per_s").second, 300.0f);
}

// At most one workers batch a second; the latest call in between is written at Close, so the run's last state
// (at the budget) is in the files however soon after the previous batch the run ended.
TEST(ServiceMetrics, WorkersOncePerSecondAndTheLastCallAtClose) {
  const std::string run = RunDir("rate");
  FakeClock clock;
  ServiceMetrics metrics(clock.fn());
  metrics.Open(run, 30);
  msg::WorkerStatus a;
  a.worker_id("h-1");
  a.env_steps_per_second(100);
  metrics.Heartbeat(a);
  metrics.Workers(100, 2);
  clock.now += std::chrono::milliseconds(400);
  metrics.Workers(200, 2);  // within the second: remembered only
  a.env_steps_per_second(400);
  metrics.Heartbeat(a);
  clock.now += std::chrono::milliseconds(599);
  metrics.Workers(300, 1);  // still within the second: replaces 200
  metrics.Close();
  std::vector<std::pair<int64_t, float>> alive, sum;
  for (const io::ScalarEvent& e : ReadRoleEvents(run, "coordinator").scalars)
    if (e.tag == "workers/alive") alive.push_back({e.step, e.value});
  for (const io::ScalarEvent& e : ReadRoleEvents(run, "workers").scalars)
    if (e.tag == "workers/env_steps_per_s") sum.push_back({e.step, e.value});
  EXPECT_EQ(alive, (std::vector<std::pair<int64_t, float>>{{100, 2}, {300, 1}}));
  EXPECT_EQ(sum, (std::vector<std::pair<int64_t, float>>{{100, 100}, {300, 400}}));
}

// Fed from several threads at once (as the DDS listener threads and the coordinator's loop do): every batch is
// written whole, none lost, every record's CRCs intact.
TEST(ServiceMetrics, ConcurrentCallersLoseNothing) {
  const std::string run = RunDir("threads");
  ServiceMetrics metrics;
  metrics.Open(run, 3);
  constexpr int kThreads = 4, kEach = 200;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        msg::LearnerStatus s;
        s.env_steps(static_cast<uint64_t>(t * kEach + i));
        s.updates(1);
        s.critic_loss(t * kEach + i);
        metrics.Learner(s);
        io::CurveRow row;
        row.counted_steps = t * kEach + i;
        metrics.Curve(row);
      }
    });
  for (std::thread& t : threads) t.join();
  metrics.Close();
  EXPECT_EQ(metrics.counts().written, 2u * kThreads * kEach);
  const io::EventFileContents learner = ReadRoleEvents(run, "learner");
  EXPECT_EQ(learner.records, 1u + kThreads * kEach);
  std::vector<bool> seen(kThreads * kEach, false);
  for (const io::ScalarEvent& e : learner.scalars)
    if (e.tag == "learner/critic_loss") {
      ASSERT_GE(e.step, 0);
      ASSERT_LT(e.step, kThreads * kEach);
      EXPECT_EQ(e.value, static_cast<float>(e.step));  // the step and the value of one batch stay together
      seen[e.step] = true;
    }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), true), kThreads * kEach);
  EXPECT_EQ(ReadRoleEvents(run, "coordinator").records, 1u + kThreads * kEach);
}

// Metrics never fail the run: a role whose files cannot be opened is counted and left out, the others are
// written; calls before Open and after Close are dropped, not errors.
TEST(ServiceMetrics, UnopenableRoleIsCountedAndTheOthersGoOn) {
  const std::string run = RunDir("broken");
  std::filesystem::create_directories(run + "/metrics");
  std::ofstream(run + "/metrics/learner") << "a file where the learner's event directory would go\n";
  ServiceMetrics metrics;
  msg::LearnerStatus l;
  l.env_steps(1);
  metrics.Learner(l);  // before Open
  metrics.Open(run, 3);
  EXPECT_EQ(metrics.counts().errors, 1u);
  metrics.Learner(l);
  metrics.Learner(l);
  io::CurveRow row;
  metrics.Curve(row);
  metrics.Close();
  metrics.Curve(row);  // after Close
  metrics.Close();     // idempotent
  const ServiceMetrics::Counts n = metrics.counts();
  EXPECT_EQ(n.written, 1u);
  EXPECT_EQ(n.dropped, 4u);
  EXPECT_EQ(n.errors, 1u);
  EXPECT_EQ(ByTag(ReadRoleEvents(run, "coordinator")).count("eval/rl_return"), 1u);
  EXPECT_FALSE(std::filesystem::exists(run + "/metrics/learner.csv"));
}

}  // namespace
}  // namespace lcerl::coordinator
