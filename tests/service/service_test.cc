// The lockstep service against the reference runner: the same config and seed give the same curve.csv (every
// column but wall_seconds), generations.jsonl and final_actor.pb, byte for byte, with 2 and with 3 workers.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <condition_variable>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "common/config/config.h"
#include "common/dds/demo_samples.h"
#include "common/dds/participant.h"
#include "common/dds/security_setup.h"
#include "common/dds/vocabulary.h"
#include "common/dds/typed_topic.h"
#include "common/io/checkpoint_file.h"
#include "common/io/event_file_reader.h"
#include "deploy/reference/reference_runner.h"
#include "tests/support/paths.h"
#include "tests/support/run_files.h"
#include "tests/support/subprocess.h"

namespace lcerl {
namespace {

using testing::BinPath;
using testing::SourcePath;
using testing::Subprocess;
using testing::CurveWithoutWallTime;
using testing::JsonInt;
using testing::ReadFile;

std::string TempDir(const std::string& name) {
  const std::string dir = std::filesystem::temp_directory_path().string() + "/lcerl_service_test_" +
                          std::to_string(getpid()) + "_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

// The reference run of tiny_lockstep.pbtxt with these overrides, run once in this process.
const std::string& ReferenceDir(const std::vector<std::string>& sets = {}) {
  static std::map<std::vector<std::string>, std::string> dirs;
  auto [it, fresh] = dirs.try_emplace(sets);
  if (fresh) {
    it->second = TempDir("reference" + std::to_string(dirs.size()));
    setenv("LCERL_MODEL_DIR", LCERL_TEST_MODEL_DIR, /*overwrite=*/0);
    auto config = config::LoadRunConfig(SourcePath("tests/service/tiny_lockstep.pbtxt"), sets);
    EXPECT_TRUE(config.ok()) << config.status().ToString();
    const Status s = reference::RunReference(*config, it->second);
    EXPECT_TRUE(s.ok()) << s.ToString();
  }
  return it->second;
}

struct ServiceRun {
  int workers = 2;
  int domain = 0;
  std::string out;
  std::vector<std::string> sets;  // extra --set overrides for every role
  // Worker death: every worker gets LCERL_TEST_WORKER_KILL_IN_ELITE, and the first to run an ELITE task SIGKILLs
  // itself there, after the learner acknowledged its first transition batch (the first, not a chosen one: the
  // coordinator may hear one worker seconds before another, and then gives it every task); when it is gone, a
  // late worker starts.
  bool kill_one = false;
  // After the kill, a late worker joins (with service.worker_idle_exit_seconds, so that it leaves by itself if it
  // arrives after the run's end and misses the STOP). Not in async mode, where the rest of a tiny run can be over
  // before it joins and "the late joiner took tasks" could not be asserted.
  bool late_joiner = true;
  // Every worker gets LCERL_TEST_WORKER_STOP_IN_ELITE: the first to run an ELITE task (after the killed one's)
  // SIGSTOPs itself there, holding it; stop_seconds later (longer than the 3 s lease: it is declared dead and its
  // task re-issued) it is woken.
  bool stop_one = false;
  int stop_seconds = 5;
  std::string security_dir;  // DDS Security for every role (`lcerl security init`'s directory); empty: off
  int deadline_seconds = 300;  // the coordinator's exit, or the test fails (below the ctest TIMEOUT of 480 s)
  mutable std::vector<pid_t> worker_pids;  // filled by RunService, in start order (the late joiner last)
  mutable pid_t killed_pid = -1;  // with kill_one: the worker that killed itself, once RunService returns
};

// The pid a worker wrote in a test hook's claim file (rollout_worker/worker_service.h), or -1 while none has.
pid_t ClaimedBy(const std::string& claim_file) {
  const std::string text = ReadFile(claim_file);
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return -1;
  return static_cast<pid_t>(std::stol(text));
}

std::string RunId(const ServiceRun& run) {
  return "service-test-" + std::to_string(getpid()) + "-" + std::to_string(run.domain);
}

std::vector<std::string> RoleArgs(const ServiceRun& run, const std::string& bin) {
  std::vector<std::string> args{BinPath(bin), "--config", SourcePath("tests/service/tiny_lockstep.pbtxt"),
                                "--domain", std::to_string(run.domain), "--set", "run_id=" + RunId(run),
                                "--set", "output_dir=" + run.out, "--log-level", "warn"};
  for (const std::string& s : run.sets) args.insert(args.end(), {"--set", s});
  if (!run.security_dir.empty()) args.insert(args.end(), {"--security", run.security_dir});
  return args;
}

// Waits until `count` distinct workers of run_id have sent a heartbeat on lcerl/status/worker that says their
// transitions reach a reader (the learner's: started first). A worker that matched no peer rejoins the domain
// after service.rejoin_seconds (15 s) and is counted then.
bool WaitForWorkers(int domain, const std::string& run_id, size_t count, const std::string& security_dir = "") {
  lcerl::dds::ParticipantOptions options;
  options.domain = domain;
  options.role = "test";
  options.security_dir = security_dir;  // a monitor identity
  auto participant = lcerl::dds::Participant::Create(options);
  if (!participant.ok()) return false;
  std::mutex mu;
  std::set<std::string> seen;
  auto reader = lcerl::dds::TopicReader<lcerl::msg::WorkerStatus>::Create(
      **participant, lcerl::dds::TopicId::kWorkerStatus, run_id, [&](const lcerl::msg::WorkerStatus& m) {
        std::lock_guard<std::mutex> lock(mu);
        if (m.transition_readers() > 0) seen.insert(m.worker_id());
      });
  if (!reader.ok()) return false;
  return lcerl::dds::WaitUntil([&] {
    std::lock_guard<std::mutex> lock(mu);
    return seen.size() >= count;
  }, std::chrono::seconds(60));
}

// Runs coordinator, learner and workers as separate processes; returns the coordinator's exit code.
int RunService(const ServiceRun& run) {
  Subprocess learner(RoleArgs(run, "lcerl-learner"), Subprocess::Output::kParent);
  const std::string hooks = TempDir("hooks" + std::to_string(run.domain));
  const std::string kill_claim = hooks + "/killed", stop_claim = hooks + "/stopped";
  std::filesystem::create_directories(hooks);  // empty: TempDir removed what an earlier run left
  if (run.kill_one) setenv("LCERL_TEST_WORKER_KILL_IN_ELITE", kill_claim.c_str(), 1);
  if (run.stop_one) setenv("LCERL_TEST_WORKER_STOP_IN_ELITE", stop_claim.c_str(), 1);
  std::vector<std::unique_ptr<Subprocess>> pool;
  for (int i = 0; i < run.workers; ++i) {
    pool.push_back(std::make_unique<Subprocess>(RoleArgs(run, "lcerl-worker"), Subprocess::Output::kParent));
    run.worker_pids.push_back(pool.back()->pid());
  }
  unsetenv("LCERL_TEST_WORKER_KILL_IN_ELITE");
  unsetenv("LCERL_TEST_WORKER_STOP_IN_ELITE");
  // Wakes the stopped worker stop_seconds after it stopped itself (WNOWAIT: its exit stays for Wait() below).
  std::atomic<bool> run_over{false};
  std::thread waker;
  if (run.stop_one) {
    waker = std::thread([&run_over, &stop_claim, seconds = run.stop_seconds] {
      pid_t pid = -1;
      while (!run_over && (pid = ClaimedBy(stop_claim)) < 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (pid < 0) return;  // no worker stopped itself
      siginfo_t info{};
      if (waitid(P_PID, static_cast<id_t>(pid), &info, WSTOPPED | WEXITED | WNOWAIT) != 0) return;
      if (info.si_code != CLD_STOPPED) return;  // it ended without stopping
      std::this_thread::sleep_for(std::chrono::seconds(seconds));
      kill(pid, SIGCONT);
    });
  }
  // The worker to be killed must be in the run before it starts, or the others may take every elite task.
  if (run.kill_one) {
    EXPECT_TRUE(WaitForWorkers(run.domain, RunId(run), pool.size(), run.security_dir)) << "workers did not start";
  }
  Subprocess coordinator(RoleArgs(run, "lcerl-coordinator"), Subprocess::Output::kParent);
  size_t killed_index = pool.size();
  if (run.kill_one) {
    // Bounded: a run whose workers never matched their peers (their own warnings say so above) runs no elite task.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(run.deadline_seconds);
    while ((run.killed_pid = ClaimedBy(kill_claim)) < 0 && std::chrono::steady_clock::now() < deadline &&
           !coordinator.TryWait())
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (size_t i = 0; i < pool.size(); ++i)
      if (pool[i]->pid() == run.killed_pid) killed_index = i;
    const int killed = killed_index == pool.size()
                           ? -1
                           : pool[killed_index]->WaitFor(std::chrono::seconds(run.deadline_seconds)).value_or(-1);
    EXPECT_EQ(killed, 128 + SIGKILL) << "no worker killed itself (none ran an elite task within "
                                     << run.deadline_seconds << " s, or the run was over first)";
    // A late joiner only makes sense while the run goes on: after a clean exit the run is over.
    if (killed == 128 + SIGKILL && run.late_joiner) {
      std::vector<std::string> args = RoleArgs(run, "lcerl-worker");
      // 20 s, not less: on a loaded host a new worker was seen to find the coordinator only after more than 5 s.
      args.insert(args.end(), {"--set", "service.worker_idle_exit_seconds=20"});
      pool.push_back(std::make_unique<Subprocess>(args, Subprocess::Output::kParent));  // joins the running run
      run.worker_pids.push_back(pool.back()->pid());
    }
  }
  // Bounded: a run that hangs fails here, naming who did not finish (the roles' own lines are in the test's
  // output), and the destructors stop every role.
  const std::optional<int> code = coordinator.WaitFor(std::chrono::seconds(run.deadline_seconds));
  run_over = true;
  if (!code) {
    ADD_FAILURE() << "the coordinator did not finish within " << run.deadline_seconds << " s";
    for (auto& worker : pool)  // a stopped worker too, so that the waker returns (not one reaped: its pid is gone)
      if (!worker->TryWait()) kill(worker->pid(), SIGKILL);
    if (waker.joinable()) waker.join();
    return -1;
  }
  if (waker.joinable()) waker.join();
  // The coordinator's STOP ends the others with 0, all within 60 s (a late joiner that arrived after the run's
  // end leaves by itself 20 s after, exit 0 too).
  const auto stops_by = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  auto left = [&] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(stops_by - std::chrono::steady_clock::now());
  };
  EXPECT_EQ(learner.WaitFor(left()), std::optional<int>(0)) << "the learner did not stop with 0 within 60 s";
  for (size_t i = 0; i < pool.size(); ++i) {
    if (i == killed_index) continue;
    EXPECT_EQ(pool[i]->WaitFor(left()), std::optional<int>(0))
        << "worker " << pool[i]->pid() << " did not stop with 0 within 60 s of the run's end";
  }
  return *code;
}

int RunService(int workers, int domain, const std::string& out) {
  ServiceRun run;
  run.workers = workers;
  run.domain = domain;
  run.out = out;
  return RunService(run);
}

// The inside of service.json's "worker_results" object: "<worker id>":<results accepted>, one per worker seen.
std::string WorkerResults(const std::string& json) {
  const std::string key = "\"worker_results\":{";
  const size_t from = json.find(key);
  if (from == std::string::npos) return "";
  return json.substr(from + key.size(), json.find('}', from) - from - key.size());
}

void ExpectSameAsReference(const std::string& out, const std::vector<std::string>& sets = {}) {
  const std::string& ref = ReferenceDir(sets);
  EXPECT_EQ(CurveWithoutWallTime(out + "/curve.csv"), CurveWithoutWallTime(ref + "/curve.csv"));
  EXPECT_EQ(ReadFile(out + "/generations.jsonl"), ReadFile(ref + "/generations.jsonl"));
  const std::string actor = ReadFile(out + "/final_actor.pb");
  EXPECT_FALSE(actor.empty());
  EXPECT_EQ(actor, ReadFile(ref + "/final_actor.pb"));
  EXPECT_EQ(ReadFile(out + "/best_archive_actor.pb"), ReadFile(ref + "/best_archive_actor.pb"));
  // The run had generations, so the comparison covers the EA path, not just TD3.
  const std::string generations = ReadFile(ref + "/generations.jsonl");
  EXPECT_GT(std::count(generations.begin(), generations.end(), '\n'), 1);
}

std::vector<std::vector<std::string>> CsvCells(const std::string& path) {
  std::istringstream in(ReadFile(path));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    for (std::string c; std::getline(cells_in, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(std::move(cells));
  }
  return rows;
}

// metrics/<role>.csv as (step, tag, value) rows, after checking that the role's event file reads back (both CRCs
// of every record) with the same scalars in the same order.
struct MetricRow {
  int64_t step;
  std::string tag, value;
};
std::vector<MetricRow> ReadRoleMetrics(const std::string& out, const std::string& role) {
  std::vector<MetricRow> rows;
  const auto cells = CsvCells(out + "/metrics/" + role + ".csv");
  EXPECT_FALSE(cells.empty()) << "no metrics/" << role << ".csv";
  if (cells.empty()) return rows;
  EXPECT_EQ(cells[0], (std::vector<std::string>{"wall_time", "step", "tag", "value"}));
  for (size_t i = 1; i < cells.size(); ++i) {
    EXPECT_EQ(cells[i].size(), 4u) << role << " row " << i;
    if (cells[i].size() == 4) rows.push_back({std::stoll(cells[i][1]), cells[i][2], cells[i][3]});
  }
  std::vector<std::string> event_files;
  std::error_code ec;  // a missing directory fails the count below
  for (const auto& e : std::filesystem::directory_iterator(out + "/metrics/" + role, ec))
    event_files.push_back(e.path().string());
  EXPECT_EQ(event_files.size(), 1u) << role;
  if (event_files.empty()) return rows;
  auto events = io::ReadEventFile(event_files[0]);
  EXPECT_TRUE(events.ok()) << events.status().ToString();
  if (!events.ok()) return rows;
  EXPECT_EQ(events->scalars.size(), rows.size()) << role;
  for (size_t i = 0; i < std::min(rows.size(), events->scalars.size()); ++i) {
    EXPECT_EQ(events->scalars[i].tag, rows[i].tag) << role << " scalar " << i;
    EXPECT_EQ(events->scalars[i].step, rows[i].step) << role << " scalar " << i;
    const float value = static_cast<float>(std::stod(rows[i].value));
    if (std::isnan(value)) {
      EXPECT_TRUE(std::isnan(events->scalars[i].value)) << role << " scalar " << i;
    } else {
      EXPECT_EQ(events->scalars[i].value, value) << role << " scalar " << i;
    }
  }
  return rows;
}

// Item 3 of issue 7: the coordinator writes every role's metrics. coordinator: the curve rows under the reference
// runner's tags (the same steps and values as curve.csv), one batch per generation, workers alive; learner: its
// status samples with a finite critic loss once it trains; workers: each worker's and the summed env steps/s.
void ExpectServiceMetrics(const std::string& out, int workers, int64_t budget) {
  std::vector<std::string> curve_rl, metrics_rl;
  const auto curve = CsvCells(out + "/curve.csv");
  for (size_t i = 1; i < curve.size(); ++i)
    if (curve[i].size() > 3) curve_rl.push_back(curve[i][0] + " " + curve[i][3]);
  int generation_rows = 0, alive_rows = 0;
  for (const MetricRow& r : ReadRoleMetrics(out, "coordinator")) {
    if (r.tag == "eval/rl_return") metrics_rl.push_back(std::to_string(r.step) + " " + r.value);
    generation_rows += r.tag == "generation/index";
    alive_rows += r.tag == "workers/alive";
  }
  EXPECT_FALSE(curve_rl.empty());
  EXPECT_EQ(metrics_rl, curve_rl);
  const std::string generations = ReadFile(out + "/generations.jsonl");
  EXPECT_EQ(generation_rows, std::count(generations.begin(), generations.end(), '\n'));
  EXPECT_GT(alive_rows, 0);

  // The learner samples its status once a second on its own clock, and this run is over in a few seconds: how many
  // samples fall after its first update is timing. Whatever came: every sample taken after an update carries a
  // finite critic loss and mean Q at the same step, and none taken before carries one.
  std::map<int64_t, std::map<std::string, double>> learner;  // step -> tag -> value
  int64_t last_step = -1;
  for (const MetricRow& r : ReadRoleMetrics(out, "learner")) {
    EXPECT_GE(r.step, last_step) << "learner steps go back";
    EXPECT_LE(r.step, budget);
    last_step = r.step;
    learner[r.step][r.tag] = std::stod(r.value);
  }
  for (const auto& [step, tags] : learner) {
    ASSERT_EQ(tags.count("learner/updates"), 1u) << "learner batch at " << step;
    const bool trained = tags.at("learner/updates") > 0;
    for (const char* tag : {"learner/critic_loss", "learner/mean_q"}) {
      EXPECT_EQ(tags.count(tag), trained ? 1u : 0u) << tag << " at " << step;
      if (trained && tags.count(tag)) {
        EXPECT_TRUE(std::isfinite(tags.at(tag))) << tag << " at " << step;
      }
    }
  }

  std::set<std::string> per_worker;
  int sums = 0;
  for (const MetricRow& r : ReadRoleMetrics(out, "workers")) {
    EXPECT_LE(r.step, budget);
    if (r.tag == "workers/env_steps_per_s") {
      ++sums;
    } else if (r.tag.size() > 16 && r.tag.substr(r.tag.size() - 16) == "/env_steps_per_s") {
      per_worker.insert(r.tag);
    }
  }
  EXPECT_GT(sums, 0);
  EXPECT_EQ(per_worker.size(), static_cast<size_t>(workers));
}

TEST(ServiceLockstep, TwoWorkersMatchReferenceBitForBit) {
  const std::string out = TempDir("two");
  ASSERT_EQ(RunService(2, 171, out), 0);
  ExpectSameAsReference(out);
  ExpectServiceMetrics(out, 2, 3000);
}

// The study's variants run in the one driver, so the service runs them too: re-evaluated archive entries (their
// evaluation counts in the checkpoint-free run) and elites with exploration noise (drawn on the workers).
TEST(ServiceLockstep, StudyVariantsMatchReferenceBitForBit) {
  ServiceRun run;
  run.domain = 178;
  run.out = TempDir("variants");
  run.sets = {"lcerl.archive_reevaluation=true", "lcerl.elite_exploration_noise=0.1"};
  ASSERT_EQ(RunService(run), 0);
  ExpectSameAsReference(run.out, run.sets);
}

// EVERY_STEP counting: the fitness episodes count in j, one evaluation at a time (FITNESS_STEPS), so curve rows are
// taken inside a generation's fitness evaluations, with the total past the label, exactly where the reference runner
// takes them.
TEST(ServiceLockstep, EveryStepCountingMatchesReferenceBitForBit) {
  ServiceRun run;
  run.domain = 186;
  run.out = TempDir("every_step");
  // A row every 100 steps, so that some fall inside a batch of fitness steps (10 of 30 on this run).
  run.sets = {"budget.counting=EVERY_STEP", "eval.interval_steps=100"};
  ASSERT_EQ(RunService(run), 0);
  ExpectSameAsReference(run.out, run.sets);
  const std::vector<std::vector<std::string>> rows = CsvCells(run.out + "/curve.csv");
  ASSERT_GT(rows.size(), 2u);
  ASSERT_EQ(rows[0][0], "counted_steps");
  ASSERT_EQ(rows[0][1], "total_env_steps");
  int passed_by_fitness = 0;
  for (size_t i = 1; i < rows.size(); ++i) {
    EXPECT_GE(std::stoll(rows[i][1]), std::stoll(rows[i][0])) << "row " << i;
    passed_by_fitness += std::stoll(rows[i][1]) > std::stoll(rows[i][0]);
  }
  EXPECT_GT(passed_by_fitness, 0) << "no curve point was passed inside a batch of fitness steps: the test would not "
                                     "cover FITNESS_STEPS";
}

// Run control as a user sends it (lcerl-topics control), to a live run: PAUSE, then (the coordinator reporting
// "paused", and once the work already out has finished) j stands still over several status samples, then RESUME.
// Returns what went wrong, or "".
std::string PauseAndResume(const ServiceRun& run) {
  std::mutex mu;
  std::condition_variable cv;
  std::vector<lcerl::msg::CoordinatorStatus> samples;
  lcerl::dds::ParticipantOptions options;
  options.domain = run.domain;
  options.role = "test";
  auto participant = lcerl::dds::Participant::Create(options);
  if (!participant.ok()) return participant.status().ToString();
  auto reader = lcerl::dds::TopicReader<lcerl::msg::CoordinatorStatus>::Create(
      **participant, lcerl::dds::TopicId::kCoordinatorStatus, RunId(run), [&](const lcerl::msg::CoordinatorStatus& m) {
        std::lock_guard<std::mutex> lock(mu);
        samples.push_back(m);
        cv.notify_all();
      });
  if (!reader.ok()) return reader.status().ToString();
  // Waits until pred holds for the samples so far; false after 60 s.
  auto wait = [&](const std::function<bool()>& pred) {
    std::unique_lock<std::mutex> lock(mu);
    return cv.wait_for(lock, std::chrono::seconds(60), pred);
  };
  auto control = [&](const char* command) {
    Subprocess topics({BinPath("lcerl-topics"), "control", command, "--run-id", RunId(run), "--domain",
                       std::to_string(run.domain), "--log-level", "warn"});
    return topics.Wait();
  };
  if (!wait([&] { return !samples.empty() && samples.back().counted_steps() > 0; }))
    return "no coordinator status with j > 0";
  if (control("PAUSE") != 0) return "lcerl-topics control PAUSE failed";
  std::string failure;
  // Settled: two paused samples in a row with the same j (what was out when PAUSE came has come back).
  size_t settled = 0;
  auto is_settled = [&] {
    for (size_t i = 1; i < samples.size(); ++i)
      if (samples[i - 1].phase() == "paused" && samples[i].phase() == "paused" &&
          samples[i - 1].counted_steps() == samples[i].counted_steps())
        return (settled = i), true;
    return false;
  };
  if (!wait(is_settled)) {
    std::lock_guard<std::mutex> lock(mu);
    failure = "the run did not hold still after PAUSE (" + std::to_string(samples.size()) +
              " status samples; the last: phase " + samples.back().phase() + ", j " +
              std::to_string(samples.back().counted_steps()) + ")";
  } else if (!wait([&] { return samples.size() >= settled + 4; })) {
    failure = "no status samples while paused";
  } else {
    std::lock_guard<std::mutex> lock(mu);
    for (size_t i = settled; i < settled + 4; ++i)
      if (samples[i].phase() != "paused" || samples[i].counted_steps() != samples[settled].counted_steps())
        failure = "sample " + std::to_string(i) + " while paused: phase " + samples[i].phase() + ", j " +
                  std::to_string(samples[i].counted_steps()) + " (held at j " +
                  std::to_string(samples[settled].counted_steps()) + ")";
  }
  if (control("RESUME") != 0) {
    if (failure.empty()) failure = "lcerl-topics control RESUME failed";
    control("STOP");  // a run left paused would never end: the test fails instead of timing out
  }
  return failure;
}

// A lockstep run paused and resumed ends bit for bit as one that was never paused.
TEST(ServiceLockstep, PausedAndResumedThroughLcerlTopicsEqualsUninterrupted) {
  ServiceRun run;
  run.domain = 179;
  run.out = TempDir("paused");
  // Long enough for lcerl-topics to discover the run and pause it: at 6,000 an idle 2-core machine ended it first.
  run.sets = {"budget.counted_steps=20000"};
  std::string failure;
  std::thread controller([&] { failure = PauseAndResume(run); });
  const int code = RunService(run);
  controller.join();
  ASSERT_TRUE(failure.empty()) << failure;
  ASSERT_EQ(code, 0);
  ExpectSameAsReference(run.out, run.sets);
}

// Async: the learner stops stepping and updating while paused, and the run still ends at the exact budget.
TEST(ServiceAsync, PausedAndResumedThroughLcerlTopicsEndsAtTheBudget) {
  ServiceRun run;
  run.domain = 185;
  run.out = TempDir("async_paused");
  // Long enough for lcerl-topics to discover the run and pause it: at 3,000 steps an idle 2-core machine ended the
  // run in 2 s, before `lcerl-topics control` had found a role to tell (it listens at least 2 s).
  run.sets = {"service.mode=ASYNC", "budget.counted_steps=30000"};
  std::string failure;
  std::thread controller([&] { failure = PauseAndResume(run); });
  const int code = RunService(run);
  controller.join();
  ASSERT_TRUE(failure.empty()) << failure;
  ASSERT_EQ(code, 0);
  const std::string output = ReadFile(run.out + "/output.json");
  EXPECT_EQ(JsonInt(output, "counted_steps"), 30000) << output;
}

TEST(ServiceLockstep, ThreeWorkersMatchReferenceBitForBit) {
  const std::string out = TempDir("three");
  ASSERT_EQ(RunService(3, 172, out), 0);
  ExpectSameAsReference(out);
}

// Item 5 of issue 6: a worker killed (SIGKILL) in the middle of an EA generation, after the learner holds part of
// its elite episode. The coordinator notices (heartbeat lease), re-issues its task under the same id, the learner
// drops the repeated transitions, a worker that joins late takes tasks, and the outputs still match the reference.
TEST(ServiceWorkers, KilledWorkerTasksReissuedExactlyOnceAndLateJoinerServes) {
  ServiceRun run;
  run.domain = 180;
  run.out = TempDir("killed");
  run.kill_one = true;
  ASSERT_EQ(RunService(run), 0);
  ExpectSameAsReference(run.out);
  const std::string json = ReadFile(run.out + "/service.json");
  EXPECT_EQ(JsonInt(json, "learner_counted_steps"), 3000) << json;
  EXPECT_EQ(JsonInt(json, "workers_lost"), 1) << json;
  EXPECT_GE(JsonInt(json, "tasks_reissued"), 1) << json;
  // The dead worker's first batch reached the learner before it died; the re-run repeated it: dropped, not counted.
  EXPECT_GT(JsonInt(json, "duplicates_dropped"), 0) << json;
  EXPECT_GT(JsonInt(json, "elite_transitions_expected"), 0) << json;
  EXPECT_EQ(JsonInt(json, "elite_transitions_applied"), JsonInt(json, "elite_transitions_expected")) << json;
  // Three workers were seen; the survivor and the late joiner both delivered results. (The killed worker may have
  // finished nothing: it dies in its first elite, which can be its first task.)
  const std::string results = WorkerResults(json);
  EXPECT_EQ(std::count(results.begin(), results.end(), ':'), 3) << json;
  ASSERT_EQ(run.worker_pids.size(), 3u);
  for (size_t i : {0, 1, 2}) {
    if (run.worker_pids[i] == run.killed_pid) continue;
    const std::string id = "-" + std::to_string(run.worker_pids[i]) + "\":";  // worker ids are <host>-<pid>
    const size_t at = results.find(id);
    ASSERT_NE(at, std::string::npos) << "worker " << run.worker_pids[i] << " missing: " << json;
    EXPECT_GT(std::stoll(results.substr(at + id.size())), 0) << (i < 2 ? "the survivor" : "the late joiner")
                                                             << " took no task: " << json;
  }
}

// ERL (coordinator/erl_driver.h) through the service: its population's episodes are ELITE tasks on the workers and
// its RL episodes the learner's, in the reference runner's order, so the files are the reference run's bit for
// bit. 10 individuals x 7 episodes are 70 tasks a generation: with service.elite_window 8, nine ELITES commands
// (service_ports.cc), each window sent while the learner applies the one before, and the budget ends the third
// generation in one of its windows.
std::vector<std::string> ErlSets() {
  return {"algorithm=ERL", "erl.population_size=10", "erl.episodes_per_actor=7", "erl.sync_period=1",
          "budget.counted_steps=12000", "lcerl.elite_exploration_noise=0.1"};
}

// output.json without its timings (wall_seconds, update_seconds: each run's own).
std::string OutputWithoutTimings(const std::string& dir) {
  std::string json = ReadFile(dir + "/output.json");
  for (const std::string key : {"\"wall_seconds\":", "\"update_seconds\":"}) {
    const size_t at = json.find(key);
    if (at == std::string::npos) continue;
    const size_t end = json.find_first_of(",}", at);
    json.erase(at, end - at);
  }
  return json;
}

TEST(ServiceLockstep, ErlMatchesReferenceBitForBit) {
  ServiceRun run;
  run.domain = 201;
  run.out = TempDir("erl");
  run.sets = ErlSets();
  run.sets.push_back("service.elite_window=8");
  ASSERT_EQ(RunService(run), 0);
  ExpectSameAsReference(run.out, run.sets);
  const std::string& ref = ReferenceDir(run.sets);
  EXPECT_FALSE(ReadFile(run.out + "/output.json").empty());
  EXPECT_EQ(OutputWithoutTimings(run.out), OutputWithoutTimings(ref));
  const std::string generations = ReadFile(ref + "/generations.jsonl");
  EXPECT_NE(generations.find("\"operator\":\"rl_sync\""), std::string::npos) << "no generation after a sync";
  const std::string first = generations.substr(0, generations.find('\n'));
  const size_t steps_at = first.find("\"elite_steps\":[");
  ASSERT_NE(steps_at, std::string::npos) << first;
  const std::string steps = first.substr(steps_at, first.find(']', steps_at) - steps_at);
  EXPECT_EQ(std::count(steps.begin(), steps.end(), ','), 69) << "70 population episodes in generation 0: " << first;
  const std::string last = generations.substr(generations.rfind('\n', generations.size() - 2) + 1);
  EXPECT_LT(JsonInt(last, "counted_steps_end"), 12000) << "the budget cut no generation: " << last;
  const std::string json = ReadFile(run.out + "/service.json");
  EXPECT_GT(JsonInt(json, "elite_transitions_expected"), 0) << json;
  EXPECT_EQ(JsonInt(json, "elite_transitions_applied"), JsonInt(json, "elite_transitions_expected")) << json;
}

// A worker killed in one of ERL's population episodes: its task re-issued, its transitions applied once, the run
// still the reference's.
TEST(ServiceWorkers, ErlKilledWorkerTaskReissuedExactlyOnce) {
  ServiceRun run;
  run.domain = 206;
  run.out = TempDir("erl_killed");
  run.sets = ErlSets();
  run.kill_one = true;
  run.late_joiner = false;
  ASSERT_EQ(RunService(run), 0);
  ExpectSameAsReference(run.out, run.sets);
  const std::string json = ReadFile(run.out + "/service.json");
  EXPECT_EQ(JsonInt(json, "workers_lost"), 1) << json;
  EXPECT_GE(JsonInt(json, "tasks_reissued"), 1) << json;
  EXPECT_EQ(JsonInt(json, "elite_transitions_applied"), JsonInt(json, "elite_transitions_expected")) << json;
}

// Another process writes under the live run's id (the door DDS Security closes, open here): learner reports,
// task results and state replies that answer nothing asked, a phantom worker that beats as busy but never
// answers, and one CHECKPOINT written over and over. The run refuses them, re-issues what the phantom held, takes
// one checkpoint, and ends with the reference runner's result bit for bit.
// A participant of another process, without a certificate, writing samples under a live run's id every 20 ms:
// learner reports, task results and state replies whose ids cycle through the run's own (1-40), heartbeats of a
// phantom worker, and a CHECKPOINT command. Everything: also transitions, weights, learner commands, tasks and
// a STOP, which an unsecured run would obey (keeping writers out is DDS Security's job).
class Injector {
 public:
  Injector(int domain, std::string run_id, bool everything = false) : everything_(everything) {
    thread_ = std::thread([this, domain, id = std::move(run_id)] { Inject(domain, id); });
  }
  ~Injector() { Stop(); }
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  uint64_t written() const { return written_.load(); }
  // The most readers any of its writers matched at once: the run's roles, unless they keep it out.
  int matched_readers() const { return matched_.load(); }

 private:
  void Inject(int domain, const std::string& id) {
    lcerl::dds::ParticipantOptions options;
    options.domain = domain;
    options.role = "injector";
    auto participant = lcerl::dds::Participant::Create(options);
    ASSERT_TRUE(participant.ok()) << participant.status().ToString();
    auto reports = lcerl::dds::TopicWriter<lcerl::msg::LearnerReport>::Create(**participant,
                                                                              lcerl::dds::TopicId::kLearnerReports);
    auto results = lcerl::dds::TopicWriter<lcerl::msg::TaskResult>::Create(**participant,
                                                                           lcerl::dds::TopicId::kTaskResults);
    auto replies = lcerl::dds::TopicWriter<lcerl::msg::StateSampleReply>::Create(**participant,
                                                                                 lcerl::dds::TopicId::kStateReplies);
    auto phantom = lcerl::dds::TopicWriter<lcerl::msg::WorkerStatus>::Create(**participant,
                                                                             lcerl::dds::TopicId::kWorkerStatus);
    auto control = lcerl::dds::TopicWriter<lcerl::msg::RunControl>::Create(**participant,
                                                                           lcerl::dds::TopicId::kControl);
    auto transitions = lcerl::dds::TopicWriter<lcerl::msg::TransitionBatch>::Create(**participant,
                                                                                    lcerl::dds::TopicId::kTransitions);
    auto weights = lcerl::dds::TopicWriter<lcerl::msg::ActorWeights>::Create(**participant,
                                                                             lcerl::dds::TopicId::kWeights);
    auto commands = lcerl::dds::TopicWriter<lcerl::msg::LearnerCommand>::Create(
        **participant, lcerl::dds::TopicId::kLearnerCommands);
    auto tasks = lcerl::dds::TopicWriter<lcerl::msg::Task>::Create(**participant, lcerl::dds::TopicId::kTasks);
    ASSERT_TRUE(reports.ok() && results.ok() && replies.ok() && phantom.ok() && control.ok() && transitions.ok() &&
                weights.ok() && commands.ok() && tasks.ok());
    const lcerl::msg::RunControl checkpoint = lcerl::dds::DemoRunControl(id, 0);  // CHECKPOINT, command 1, "demo"
    lcerl::msg::RunControl stop = checkpoint;
    stop.command(std::string(lcerl::dds::control::kStop));
    stop.command_id(2);
    for (uint64_t i = 0; !stop_; ++i, std::this_thread::sleep_for(std::chrono::milliseconds(20))) {
      if (everything_) {
        (void)(*transitions)->Write(lcerl::dds::DemoTransitionBatch(id, i));
        (void)(*weights)->Write(lcerl::dds::DemoActorWeights(id, i + 1));
        (void)(*commands)->Write(lcerl::dds::DemoLearnerCommand(id, i % 40));
        (void)(*tasks)->Write(lcerl::dds::DemoTask(id, i % 40));
        (void)(*control)->Write(stop);
      }
      (void)(*reports)->Write(lcerl::dds::DemoLearnerReport(id, i % 40));
      (void)(*results)->Write(lcerl::dds::DemoTaskResult(id, i % 40));
      (void)(*replies)->Write(lcerl::dds::DemoStateSampleReply(id, i % 40));
      (void)(*phantom)->Write(lcerl::dds::DemoWorkerStatus(id, i));
      (void)(*control)->Write(checkpoint);
      ++written_;
      for (int n : {(*reports)->matched_readers(), (*results)->matched_readers(), (*control)->matched_readers(),
                    (*transitions)->matched_readers(), (*tasks)->matched_readers()})
        if (n > matched_.load()) matched_ = n;
    }
  }
  const bool everything_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> written_{0};
  std::atomic<int> matched_{0};
  std::thread thread_;
};

TEST(ServiceInjection, SamplesOfAnotherProcessUnderTheLiveRunIdAreRefusedAndTheRunStaysExact) {
  ServiceRun run;
  run.domain = 188;
  run.out = TempDir("injected");
  run.sets = {"service.task_timeout_seconds=3"};
  Injector injector(run.domain, RunId(run));
  const int code = RunService(run);
  injector.Stop();
  ASSERT_EQ(code, 0);
  EXPECT_GT(injector.written(), 100u);
  EXPECT_GE(injector.matched_readers(), 2) << "the injector reached no role: the test below would prove nothing";
  ExpectSameAsReference(run.out);
  const std::string json = ReadFile(run.out + "/service.json");
  EXPECT_EQ(JsonInt(json, "learner_counted_steps"), 3000) << json;
  EXPECT_EQ(JsonInt(json, "elite_transitions_applied"), JsonInt(json, "elite_transitions_expected")) << json;
  EXPECT_GT(JsonInt(json, "foreign_samples_dropped"), 0) << json;
  EXPECT_GT(JsonInt(json, "results_refused"), 0) << json;
  EXPECT_GT(JsonInt(json, "tasks_timed_out"), 0) << "the phantom held no task: " << json;
  // The CHECKPOINT was obeyed once: one checkpoint, the first.
  EXPECT_EQ(lcerl::io::ListCheckpoints(run.out + "/checkpoints", "coordinator"), (std::vector<uint64_t>{1}));
}

// A secured run: every role with its identity from `lcerl security init`. It equals the reference run bit for bit,
// and a participant without a certificate, writing on every topic under the live run id all through it (a STOP
// and a CHECKPOINT included), gets nothing in: no foreign sample reached the coordinator, no phantom worker held
// a task, no checkpoint was taken and the run went to its end.
TEST(ServiceSecurity, SecuredLockstepRunMatchesReferenceAndAParticipantWithoutCertificateGetsNothingIn) {
  ServiceRun run;
  run.domain = 169;
  run.out = TempDir("secured");
  run.security_dir = TempDir("secured_pki");
  ASSERT_TRUE(lcerl::dds::InitSecurityDir(run.security_dir, lcerl::dds::AllSecurityRoles()).ok());
  // Fast DDS 2.9 on a loaded host now and then leaves a pair of secured participants unmatched for good (seen once
  // in 15 runs here, docs/security.md): a worker that never finds the coordinator leaves after 20 s, and the run
  // goes on with the other, exact all the same.
  run.sets = {"service.task_timeout_seconds=3", "service.worker_idle_exit_seconds=20"};
  Injector injector(run.domain, RunId(run), /*everything=*/true);
  const int code = RunService(run);
  injector.Stop();
  ASSERT_EQ(code, 0);
  EXPECT_GT(injector.written(), 100u);
  // Unsecured, the same injector matches every role's readers (ServiceInjection); secured, none.
  EXPECT_EQ(injector.matched_readers(), 0);
  ExpectSameAsReference(run.out);
  const std::string json = ReadFile(run.out + "/service.json");
  EXPECT_EQ(JsonInt(json, "learner_counted_steps"), 3000) << json;
  EXPECT_EQ(JsonInt(json, "foreign_samples_dropped"), 0) << json;
  EXPECT_EQ(JsonInt(json, "results_refused"), 0) << json;
  EXPECT_EQ(JsonInt(json, "tasks_timed_out"), 0) << json;
  // The run went to its end and took no checkpoint: neither the STOP nor the CHECKPOINT was obeyed.
  EXPECT_TRUE(lcerl::io::ListCheckpoints(run.out + "/checkpoints", "coordinator").empty());
}

// The chaos soak's short variant (deploy/bench/chaos.sh runs the long one): four workers; one is SIGKILLed in its
// first elite task, another SIGSTOPped in its first elite task (the generation waits on it) past its lease and
// then woken, and a late worker joins (it may find the run over). The woken worker's late result and transitions
// are not applied twice: the run ends with the reference runner's result bit for bit.
TEST(ServiceChaos, FourWorkersOneKilledOneStoppedPastItsLeaseAndALateJoinerMatchReference) {
  ServiceRun run;
  run.workers = 4;
  run.domain = 168;
  run.out = TempDir("chaos");
  run.kill_one = true;
  run.stop_one = true;
  // A worker woken after the run ended missed its STOP: it leaves by itself.
  run.sets = {"service.worker_idle_exit_seconds=20"};
  ASSERT_EQ(RunService(run), 0);
  ExpectSameAsReference(run.out);
  const std::string json = ReadFile(run.out + "/service.json");
  EXPECT_EQ(JsonInt(json, "learner_counted_steps"), 3000) << json;
  EXPECT_GE(JsonInt(json, "workers_lost"), 2) << "the killed and the stopped worker: " << json;
  EXPECT_GE(JsonInt(json, "tasks_reissued"), 2) << "the elite tasks of both: " << json;
  EXPECT_GT(JsonInt(json, "elite_transitions_expected"), 0) << json;
  EXPECT_EQ(JsonInt(json, "elite_transitions_applied"), JsonInt(json, "elite_transitions_expected")) << json;
  const std::string results = WorkerResults(json);
  EXPECT_GE(std::count(results.begin(), results.end(), ':'), 4) << "the four workers: " << json;
}

// A worker that finds no coordinator of its run (e.g. started after the run ended, when the run's STOP is gone
// with the coordinator) leaves by itself after service.worker_idle_exit_seconds, with exit code 0 and a line
// saying why; without that field it waits.
TEST(ServiceWorkers, WorkerWithoutCoordinatorLeavesAfterIdleExitSeconds) {
  ServiceRun run;
  run.domain = 184;
  run.out = TempDir("idle-exit");
  std::vector<std::string> leaving = RoleArgs(run, "lcerl-worker");
  leaving.insert(leaving.end(), {"--set", "service.worker_idle_exit_seconds=2"});
  Subprocess waits(RoleArgs(run, "lcerl-worker"), Subprocess::Output::kParent);
  Subprocess leaves(leaving, /*merge_stderr=*/true);
  const auto start = std::chrono::steady_clock::now();
  bool said_why = false;
  while (auto line = leaves.ReadLine(std::chrono::seconds(30))) {
    if (line->find("no coordinator of run " + RunId(run)) != std::string::npos &&
        line->find("leaving") != std::string::npos)
      said_why = true;
  }
  EXPECT_TRUE(said_why);
  EXPECT_EQ(leaves.Wait(), 0);
  EXPECT_GE(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  EXPECT_FALSE(waits.TryWait()) << "a worker without worker_idle_exit_seconds left";
  kill(waits.pid(), SIGTERM);
  EXPECT_EQ(waits.Wait(), 0);
}

// A worker whose participant matched none of its run's peers (seen under Fast DDS 2.9, secured and not; here
// made certain by LCERL_TEST_FIRST_JOIN_DOMAIN, which puts its first participant on a domain of its own) leaves
// the domain and joins it again after service.rejoin_seconds. It is the run's only worker, so the run completes
// only if the rejoined participant serves: it ends with the reference runner's result.
TEST(ServiceWorkers, AWorkerThatMatchedNoPeerRejoinsWithANewParticipantAndServes) {
  ServiceRun run;
  run.domain = 156;
  run.out = TempDir("rejoin");
  run.sets = {"service.rejoin_seconds=2"};
  Subprocess learner(RoleArgs(run, "lcerl-learner"), Subprocess::Output::kParent);
  setenv("LCERL_TEST_FIRST_JOIN_DOMAIN", "159", 1);
  Subprocess worker(RoleArgs(run, "lcerl-worker"), Subprocess::Output::kPipeWithStderr);
  unsetenv("LCERL_TEST_FIRST_JOIN_DOMAIN");
  Subprocess coordinator(RoleArgs(run, "lcerl-coordinator"), Subprocess::Output::kParent);
  bool on_other_domain = false, rejoined = false;
  // Until the worker's STOP closes its output, for at most 180 s (then the checks below fail).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(180);
  while (auto line = worker.ReadLine(std::chrono::duration_cast<std::chrono::milliseconds>(
             deadline - std::chrono::steady_clock::now()))) {
    std::cout << *line << "\n";
    if (line->find("test hook: the first participant joins domain 159") != std::string::npos) on_other_domain = true;
    if (!rejoined && line->find("joining it again with a new participant") != std::string::npos) {
      EXPECT_NE(line->find("the coordinator's task writer"), std::string::npos) << *line;
      EXPECT_NE(line->find("the learner's transition reader"), std::string::npos) << *line;
      rejoined = true;
    }
  }
  EXPECT_TRUE(on_other_domain) << "the test hook did not act: this test would not test a rejoin";
  EXPECT_TRUE(rejoined) << "the worker said nothing of a rejoin";
  ASSERT_EQ(coordinator.WaitFor(std::chrono::seconds(120)), std::optional<int>(0));
  EXPECT_EQ(worker.WaitFor(std::chrono::seconds(30)), std::optional<int>(0));
  EXPECT_EQ(learner.WaitFor(std::chrono::seconds(30)), std::optional<int>(0));
  ExpectSameAsReference(run.out);
  const std::string results = WorkerResults(ReadFile(run.out + "/service.json"));
  EXPECT_EQ(std::count(results.begin(), results.end(), ':'), 1) << results;
}

// A coordinator whose learner and workers never come says so, and names what it waits for, every
// service.wait_warning_seconds, at warn level: a peer that never matches is not a silent hang.
TEST(ServiceWorkers, ACoordinatorWithoutPeersNamesWhatItWaitsFor) {
  ServiceRun run;
  run.domain = 155;
  run.out = TempDir("lonely");
  std::vector<std::string> args = RoleArgs(run, "lcerl-coordinator");
  args.insert(args.end(), {"--set", "service.wait_warning_seconds=1"});
  Subprocess coordinator(args, /*merge_stderr=*/true);
  std::vector<std::string> warnings;
  while (warnings.size() < 2) {
    auto line = coordinator.ReadLine(std::chrono::seconds(30));
    if (!line) break;
    if (line->find("still waiting after") != std::string::npos) warnings.push_back(*line);
  }
  ASSERT_EQ(warnings.size(), 2u) << "no warning about the missing peers";
  for (const std::string& w : warnings) {
    EXPECT_NE(w.find("the learner's reader of lcerl/learner_commands"), std::string::npos) << w;
    EXPECT_NE(w.find("the learner's writer of lcerl/learner_reports"), std::string::npos) << w;
    EXPECT_NE(w.find("a worker's heartbeat on lcerl/status/worker"), std::string::npos) << w;
    EXPECT_NE(w.find(" warning "), std::string::npos) << "not at warn level: " << w;
  }
  kill(coordinator.pid(), SIGTERM);
  coordinator.Wait();
}

// Item 2 of issue 6: async mode (the learner trains on whatever has arrived at update_to_data_ratio, workers
// pipeline the next generation) completes with the exact counted-step budget and a row at every interval.
TEST(ServiceAsync, CompletesExactBudgetWithSaneCurve) {
  ServiceRun run;
  run.domain = 181;
  run.out = TempDir("async");
  // The side thread on whatever the host (AUTO leaves it off on 2 CPUs; the async kill test below runs that way).
  run.sets = {"service.mode=ASYNC", "service.side_thread=SIDE_THREAD_ON"};
  ASSERT_EQ(RunService(run), 0);
  const std::string json = ReadFile(run.out + "/service.json");
  EXPECT_EQ(JsonInt(json, "learner_counted_steps"), 3000) << json;
  // update_to_data_ratio 1: one update per counted step after the 1,000-step warm-up (the first at j = 1,000).
  EXPECT_EQ(JsonInt(json, "learner_updates"), 2001) << json;
  EXPECT_GT(JsonInt(json, "elite_transitions_applied"), 0) << json;
  EXPECT_EQ(JsonInt(json, "elite_transitions_applied"), JsonInt(json, "elite_transitions_expected")) << json;
  std::istringstream curve(ReadFile(run.out + "/curve.csv"));
  std::string line;
  std::getline(curve, line);  // header
  std::vector<int64_t> steps;
  while (std::getline(curve, line)) {
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
    ASSERT_GE(cells.size(), 5u) << line;
    steps.push_back(std::stoll(cells[0]));
    EXPECT_TRUE(std::isfinite(std::stod(cells[3]))) << line;
    EXPECT_TRUE(std::isfinite(std::stod(cells[4]))) << line;
  }
  EXPECT_EQ(steps, (std::vector<int64_t>{0, 1000, 2000, 3000}));
  const std::string generations = ReadFile(run.out + "/generations.jsonl");
  EXPECT_GE(std::count(generations.begin(), generations.end(), '\n'), 1);
  // The SGD children, made on the learner's side thread, came back and were evaluated like the DOPM children.
  EXPECT_NE(generations.find("{\"id\":1,\"operator\":\"sgd\",\"fitness\":"), std::string::npos) << generations;
  EXPECT_FALSE(ReadFile(run.out + "/final_actor.pb").empty());
  ExpectServiceMetrics(run.out, 2, 3000);
}

// A network namespace joined to the root namespace by a veth pair: a second "host" for one test. Everything it
// made is deleted when it goes (deleting the namespace deletes the veth end inside it, and with it the pair).
class NetnsGuard {
 public:
  // Empty error(): made. Addresses 10.231.<n>.1 (root side) and .2 (inside), n from our pid.
  NetnsGuard() {
    const int n = static_cast<int>(getpid() % 250) + 1;
    ns_ = "lcerl-test-" + std::to_string(getpid());
    veth_ = "lcv" + std::to_string(getpid());
    root_ip_ = "10.231." + std::to_string(n) + ".1";
    inner_ip_ = "10.231." + std::to_string(n) + ".2";
    if (!Sh("ip netns add " + ns_)) {
      error_ = "'ip netns add' failed";
      return;
    }
    made_ = true;
    const std::string in = "ip netns exec " + ns_ + " ";
    if (!Sh("ip link add " + veth_ + "a type veth peer name " + veth_ + "b") ||
        !Sh("ip link set " + veth_ + "b netns " + ns_) || !Sh("ip addr add " + root_ip_ + "/24 dev " + veth_ + "a") ||
        !Sh("ip link set " + veth_ + "a up") || !Sh(in + "ip addr add " + inner_ip_ + "/24 dev " + veth_ + "b") ||
        !Sh(in + "ip link set " + veth_ + "b up") || !Sh(in + "ip link set lo up") ||
        // Multicast discovery (SPDP) from inside leaves by the veth: the namespace has no other route.
        !Sh(in + "ip route add 224.0.0.0/4 dev " + veth_ + "b"))
      error_ = "could not set up the veth pair";
  }
  ~NetnsGuard() {
    if (!made_) return;
    Sh("ip netns del " + ns_);
    Sh("ip link del " + veth_ + "a 2>/dev/null");  // normally gone with the namespace
  }
  const std::string& error() const { return error_; }
  const std::string& ns() const { return ns_; }
  const std::string& root_ip() const { return root_ip_; }

 private:
  static bool Sh(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()) == 0; }
  std::string ns_, veth_, root_ip_, inner_ip_, error_;
  bool made_ = false;
};

// Item 4 of issue 6: a worker on another "host" (a network namespace, UDP only: SHM would cross namespaces)
// finds the learner and the coordinator through a Discovery Server and takes every task of a lockstep run.
// Worker death in async mode: the run ends at the exact budget, and every completed elite's transitions were
// applied exactly once (the coordinator compares each elite's applied steps with its episode and fails the run on
// a mismatch), though the killed worker's first batch reached the learner before it died.
TEST(ServiceAsync, KilledWorkerTasksReissuedAndEveryEliteAppliedExactlyOnce) {
  ServiceRun run;
  run.domain = 183;
  run.out = TempDir("async-kill");
  run.sets = {"service.mode=ASYNC"};
  run.kill_one = true;
  run.late_joiner = false;
  ASSERT_EQ(RunService(run), 0);
  const std::string json = ReadFile(run.out + "/service.json");
  EXPECT_EQ(JsonInt(json, "learner_counted_steps"), 3000) << json;
  EXPECT_EQ(JsonInt(json, "learner_updates"), 2001) << json;
  EXPECT_EQ(JsonInt(json, "workers_lost"), 1) << json;
  EXPECT_GE(JsonInt(json, "tasks_reissued"), 1) << json;
  EXPECT_GT(JsonInt(json, "duplicates_dropped"), 0) << json;
  EXPECT_GT(JsonInt(json, "elite_transitions_applied"), 0) << json;
  EXPECT_EQ(JsonInt(json, "elite_transitions_applied"), JsonInt(json, "elite_transitions_expected")) << json;
  EXPECT_FALSE(ReadFile(run.out + "/final_actor.pb").empty());
}

// The walkthrough of docs/deploy.md with a network namespace as the second host: through a discovery server, or
// secured (every role with its identity from `lcerl security init`) with multicast discovery over the veth pair,
// since Fast DDS 2.9 cannot secure a discovery server.
void RunWorkerInOtherNamespace(int domain, bool secured) {
  if (geteuid() != 0) GTEST_SKIP() << "needs root to create network namespaces (ip netns add)";
  if (!secured && access("/usr/bin/fast-discovery-server", X_OK) != 0)
    GTEST_SKIP() << "no /usr/bin/fast-discovery-server (Debian: apt-get install fastdds-tools)";
  NetnsGuard net;
  if (!net.error().empty()) GTEST_SKIP() << "cannot create network namespaces here: " << net.error();
  ServiceRun run;
  run.domain = domain;
  run.out = TempDir("multihost" + std::to_string(domain));
  run.sets = {"dds.shm_transport=false"};
  std::vector<std::string> discovery_flags;
  std::unique_ptr<Subprocess> discovery;
  if (secured) {
    run.security_dir = TempDir("multihost_pki");
    ASSERT_TRUE(lcerl::dds::InitSecurityDir(run.security_dir, lcerl::dds::AllSecurityRoles()).ok());
  } else {
    const std::string port = std::to_string(12000 + getpid() % 1000);
    discovery = std::make_unique<Subprocess>(
        std::vector<std::string>{"/usr/bin/fast-discovery-server", "-i", "0", "-l", net.root_ip(), "-p", port},
        Subprocess::Output::kParent);
    discovery_flags = {"--discovery-server", net.root_ip() + ":" + port};
  }
  auto args = [&](const std::string& bin) {
    std::vector<std::string> a = RoleArgs(run, bin);
    a.insert(a.end(), discovery_flags.begin(), discovery_flags.end());
    return a;
  };
  Subprocess learner(args("lcerl-learner"), Subprocess::Output::kParent);
  std::vector<std::string> worker_args{"/usr/sbin/ip", "netns", "exec", net.ns()};
  for (const std::string& a : args("lcerl-worker")) worker_args.push_back(a);
  Subprocess worker(worker_args, Subprocess::Output::kParent);
  Subprocess coordinator(args("lcerl-coordinator"), Subprocess::Output::kParent);
  ASSERT_EQ(coordinator.Wait(), 0);
  EXPECT_EQ(learner.Wait(), 0);
  EXPECT_EQ(worker.Wait(), 0);
  ExpectSameAsReference(run.out);
  const std::string json = ReadFile(run.out + "/service.json");
  const std::string results = WorkerResults(json);
  EXPECT_EQ(std::count(results.begin(), results.end(), ':'), 1) << json;  // the one worker, in the namespace
  EXPECT_EQ(results.find(":0"), std::string::npos) << json;
}

TEST(ServiceMultiHost, WorkerInOtherNetworkNamespaceJoinsThroughDiscoveryServer) { RunWorkerInOtherNamespace(182, false); }

TEST(ServiceMultiHost, SecuredWorkerInOtherNetworkNamespaceJoinsByMulticast) { RunWorkerInOtherNamespace(154, true); }

}  // namespace
}  // namespace lcerl
