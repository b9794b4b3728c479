// `lcerl sweep` and the reference runner's checkpoints, through the real binary: a 2-arm x 2-seed sweep of tiny
// runs and its report; the same sweep killed (SIGKILL of the sweep and every run) and resumed, equal to the
// uninterrupted one; a reference run killed or stopped by SIGTERM and resumed, equal to one that was not; bad
// sweep specs exit 2 naming what is wrong.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/paths.h"
#include "tests/support/run_files.h"
#include "tests/support/subprocess.h"

namespace lcerl {
namespace {

namespace fs = std::filesystem;
using testing::BinPath;
using testing::CurveWithoutWallTime;
using testing::ReadFile;
using testing::SourcePath;
using testing::Subprocess;

// A process in a process group of its own, so that it and its children can be killed at once.
pid_t SpawnGroup(std::vector<std::string> argv, const std::string& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    FILE* out = std::freopen(log.c_str(), "a", stdout);
    if (out != nullptr) dup2(fileno(out), STDERR_FILENO);
    std::vector<char*> args;
    for (std::string& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  return pid;
}

int WaitExit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// A run command to its end; the exit code.
int RunToEnd(std::vector<std::string> argv) {
  Subprocess p(std::move(argv), /*merge_stderr=*/true);
  while (p.ReadLine(std::chrono::seconds(300))) {
  }
  return p.Wait();
}

std::vector<std::string> SweepArgs(const std::string& out) {
  // Two arms (LCERL, TD3) of the service tests' tiny run, two seeds, checkpoints every 1,000 counted steps.
  return {BinPath("lcerl"), "sweep",  "--config", SourcePath("tests/service/tiny_lockstep.pbtxt"),
          "--set", "budget.counted_steps=4000", "--set", "checkpoint.interval_steps=1000",
          "--arm", "lcerl_tiny:", "--arm", "td3_tiny::algorithm=TD3",
          "--seeds", "0-1", "--jobs", "2", "--baseline", "td3_tiny", "--progress-seconds", "1", "--out", out};
}

// output.json without the fields that measure time.
std::string OutputWithoutTimes(const std::string& path) {
  return std::regex_replace(ReadFile(path), std::regex("\"(wall_seconds|update_seconds)\":[^,}]*"), "");
}

// A run's results: what an interrupted-and-resumed run must reproduce exactly.
void ExpectSameRun(const std::string& a, const std::string& b) {
  SCOPED_TRACE(a + " vs " + b);
  const std::string curve = CurveWithoutWallTime(a + "/curve.csv");
  ASSERT_FALSE(curve.empty());
  EXPECT_EQ(curve, CurveWithoutWallTime(b + "/curve.csv"));
  EXPECT_EQ(ReadFile(a + "/generations.jsonl"), ReadFile(b + "/generations.jsonl"));
  const std::string actor = ReadFile(a + "/final_actor.pb");
  ASSERT_FALSE(actor.empty());
  EXPECT_EQ(actor, ReadFile(b + "/final_actor.pb"));
  if (fs::exists(a + "/output.json")) {
    EXPECT_EQ(OutputWithoutTimes(a + "/output.json"), OutputWithoutTimes(b + "/output.json"));
  }
  // The runner's metrics (a resume cuts them back to its checkpoint), without the times.
  auto metrics = [](const std::string& run, const char* role) {
    std::istringstream in(ReadFile(run + "/metrics/" + role + ".csv"));
    std::string rows;
    for (std::string line; std::getline(in, line);)
      if (line.find("wall_seconds") == std::string::npos) rows += line.substr(line.find(',') + 1) + "\n";
    return rows;
  };
  for (const char* role : {"reference", "trainer"})
    if (fs::exists(a + "/metrics/" + role + ".csv")) {
      EXPECT_NE(metrics(a, role).find(",eval/"), std::string::npos) << role;
      EXPECT_EQ(metrics(a, role), metrics(b, role)) << role;
    }
}

bool AnyFile(const std::string& dir, const std::string& part) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->path().string().find(part) != std::string::npos) return true;
  return false;
}

class SweepTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    base_ = testing::FreshTempDir("sweep", "suite");
    uninterrupted_ = base_ + "/uninterrupted";
    exit_code_ = RunToEnd(SweepArgs(uninterrupted_));
  }
  static std::string base_, uninterrupted_;
  static int exit_code_;
};
std::string SweepTest::base_, SweepTest::uninterrupted_;
int SweepTest::exit_code_ = -1;

TEST_F(SweepTest, CompletesWithOneRowPerArmInTheReport) {
  ASSERT_EQ(exit_code_, 0) << ReadFile(uninterrupted_ + "/logs/sweep.log");
  for (const char* arm : {"lcerl_tiny", "td3_tiny"})
    for (const char* seed : {"seed0", "seed1"}) {
      const std::string run = uninterrupted_ + "/" + arm + "/" + seed;
      EXPECT_TRUE(fs::exists(run + "/final_actor.pb")) << run;
      EXPECT_TRUE(fs::exists(run + "/config.pbtxt")) << run;
    }
  EXPECT_TRUE(fs::exists(uninterrupted_ + "/sweep.pbtxt"));
  EXPECT_TRUE(fs::exists(uninterrupted_ + "/lcerl_tiny/arm.pbtxt"));
  // The runs' own seeds and one learner thread each.
  const std::string config = ReadFile(uninterrupted_ + "/lcerl_tiny/seed1/config.pbtxt");
  EXPECT_NE(config.find("seed: 1\n"), std::string::npos) << config;
  EXPECT_NE(config.find("threads: 1\n"), std::string::npos) << config;

  std::istringstream summary(ReadFile(uninterrupted_ + "/report/summary.csv"));
  std::string header, line;
  std::getline(summary, header);
  EXPECT_EQ(header.rfind("task,arm,counting,seeds,final_mean,final_std,final_median,final_iqm,", 0), 0u) << header;
  std::vector<std::string> rows;
  while (std::getline(summary, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 2u);
  // In the plan's order; the LCERL arm is tested against the baseline, which has no p of its own.
  EXPECT_EQ(rows[0].rfind("Hopper-v4,lcerl_tiny,PAPER_LITERAL,2,", 0), 0u) << rows[0];
  EXPECT_NE(rows[0].find(",td3_tiny,0.333"), std::string::npos) << rows[0];  // exact p of 2 vs 2, whichever order
  EXPECT_EQ(rows[1].rfind("Hopper-v4,td3_tiny,PAPER_LITERAL,2,", 0), 0u) << rows[1];
  const std::string md = ReadFile(uninterrupted_ + "/report/report.md");
  EXPECT_NE(md.find("## Statistics over seeds"), std::string::npos);
  EXPECT_NE(md.find("| Hopper-v4 | lcerl_tiny | 2 |"), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(uninterrupted_ + "/report/report.html"));
  EXPECT_TRUE(fs::exists(uninterrupted_ + "/report/curves_Hopper-v4.svg"));
  EXPECT_NE(ReadFile(uninterrupted_ + "/logs/sweep.log").find("counted steps/s; ETA"), std::string::npos);

  // The critic beside every evaluation from the warm-up's end on (the first update is at j = 1,000, before that
  // row: rows 1,000 .. 4,000 of the tiny run), in both runners' metrics, under the service learner's tags.
  for (const std::string& csv : {uninterrupted_ + "/lcerl_tiny/seed0/metrics/reference.csv",
                                 uninterrupted_ + "/td3_tiny/seed0/metrics/trainer.csv"}) {
    std::istringstream rows(ReadFile(csv));
    int critic_rows = 0;
    for (std::string row; std::getline(rows, row);)
      if (row.find(",learner/critic_loss,") != std::string::npos) {
        const double loss = std::stod(row.substr(row.rfind(',') + 1));
        EXPECT_TRUE(std::isfinite(loss) && loss >= 0) << row;
        ++critic_rows;
      }
    EXPECT_EQ(critic_rows, 4) << csv;
  }

  // The same command again finds every run finished and starts none.
  ASSERT_EQ(RunToEnd(SweepArgs(uninterrupted_)), 0);
  const std::string log = ReadFile(uninterrupted_ + "/logs/sweep.log");
  EXPECT_NE(log.find("4 already finished"), std::string::npos) << log;
}

TEST_F(SweepTest, KilledMidwayAndResumedEqualsUninterrupted) {
  ASSERT_EQ(exit_code_, 0);
  const std::string dir = base_ + "/killed";
  const pid_t sweep = SpawnGroup(SweepArgs(dir), base_ + "/killed.log");
  // Kill once a run is finished and another is under way with a checkpoint: the sweep and its runs, at once.
  bool killed = false;
  for (int i = 0; i < 6000 && !killed; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    bool finished = false, checkpointed = false;
    for (const char* arm : {"lcerl_tiny", "td3_tiny"})
      for (const char* seed : {"seed0", "seed1"}) {
        const std::string run = dir + "/" + arm + "/" + seed;
        const bool done = fs::exists(run + "/final_actor.pb");
        finished |= done;
        checkpointed |= !done && AnyFile(run, ".ckpt");
      }
    if (finished && checkpointed) {
      kill(-sweep, SIGKILL);
      killed = true;
    }
  }
  ASSERT_TRUE(killed) << "the sweep never had a finished run beside a checkpointed one";
  WaitExit(sweep);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the group's runs are reaped by init

  ASSERT_EQ(RunToEnd({BinPath("lcerl"), "sweep", "--resume", dir}), 0) << ReadFile(dir + "/logs/sweep.log");
  const std::string log = ReadFile(dir + "/logs/sweep.log");
  EXPECT_NE(log.find("(resumed from its checkpoint)"), std::string::npos) << log;
  for (const char* arm : {"lcerl_tiny", "td3_tiny"})
    for (const char* seed : {"seed0", "seed1"})
      ExpectSameRun(uninterrupted_ + "/" + arm + "/" + seed, dir + "/" + arm + "/" + seed);
}

TEST_F(SweepTest, SigtermCheckpointsEveryRunAndExits130) {
  ASSERT_EQ(exit_code_, 0);
  const std::string dir = base_ + "/terminated";
  const pid_t sweep = SpawnGroup(SweepArgs(dir), base_ + "/terminated.log");
  bool sent = false;
  for (int i = 0; i < 6000 && !sent; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (AnyFile(dir + "/lcerl_tiny/seed0", "curve.csv") && AnyFile(dir + "/td3_tiny/seed0", "curve.csv")) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      kill(sweep, SIGTERM);  // the sweep only: it stops its runs
      sent = true;
    }
  }
  ASSERT_TRUE(sent);
  EXPECT_EQ(WaitExit(sweep), 130) << ReadFile(dir + "/logs/sweep.log");
  EXPECT_TRUE(AnyFile(dir + "/lcerl_tiny/seed0/checkpoints", "reference-")) << ReadFile(dir + "/logs/lcerl_tiny.seed0.log");
  EXPECT_TRUE(AnyFile(dir + "/td3_tiny/seed0/checkpoints", "trainer-")) << ReadFile(dir + "/logs/td3_tiny.seed0.log");
  ASSERT_EQ(RunToEnd({BinPath("lcerl"), "sweep", "--resume", dir}), 0) << ReadFile(dir + "/logs/sweep.log");
  for (const char* arm : {"lcerl_tiny", "td3_tiny"})
    for (const char* seed : {"seed0", "seed1"})
      ExpectSameRun(uninterrupted_ + "/" + arm + "/" + seed, dir + "/" + arm + "/" + seed);
}

// The output of a command that fails at once, and its exit code.
int Fails(std::vector<std::string> args, std::string* output) {
  Subprocess p(std::move(args), /*merge_stderr=*/true);
  output->clear();
  while (auto line = p.ReadLine(std::chrono::seconds(30))) *output += *line + "\n";
  return p.Wait();
}

TEST(SweepSpec, BadSpecsExit2NamingTheProblem) {
  const std::string out = testing::FreshTempDir("sweep", "bad") + "/sweep";
  const std::string config = SourcePath("tests/service/tiny_lockstep.pbtxt");
  std::string output;
  EXPECT_EQ(Fails({BinPath("lcerl"), "sweep", "--config", config, "--grid", "lcerl.bogus=1,2", "--seeds", "0-1",
                   "--out", out}, &output), 2);
  EXPECT_NE(output.find("--grid lcerl.bogus=1,2"), std::string::npos) << output;
  EXPECT_NE(output.find("bogus"), std::string::npos) << output;
  EXPECT_EQ(Fails({BinPath("lcerl"), "sweep", "--config", config, "--grid", "lcerl.delta=0.2,abc", "--seeds", "0-1",
                   "--out", out}, &output), 2);
  EXPECT_NE(output.find("lcerl.delta=abc"), std::string::npos) << output;
  EXPECT_NE(output.find("not a number"), std::string::npos) << output;
  EXPECT_EQ(Fails({BinPath("lcerl"), "sweep", "--config", config, "--seeds", "4-2", "--out", out}, &output), 2);
  EXPECT_NE(output.find("--seeds 4-2: the range 4-2 is empty"), std::string::npos) << output;
  EXPECT_EQ(Fails({BinPath("lcerl"), "sweep", "--config", config, "--arm", "a/b:" + config, "--seeds", "0",
                   "--out", out}, &output), 2);
  EXPECT_NE(output.find("the name 'a/b'"), std::string::npos) << output;
  EXPECT_EQ(Fails({BinPath("lcerl"), "sweep", "--config", config, "--set", "lcerl.clusters=99", "--seeds", "0",
                   "--out", out}, &output), 2);
  EXPECT_NE(output.find("lcerl.clusters"), std::string::npos) << output;
  EXPECT_EQ(Fails({BinPath("lcerl"), "sweep", "--resume", out + "-none"}, &output), 2);
  EXPECT_NE(output.find("holds no sweep"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(out)) << "nothing is written for a plan that does not validate";
}

TEST(SweepSpec, AnotherPlanInTheSameDirectoryIsRefused) {
  const std::string base = testing::FreshTempDir("sweep", "other");
  const std::string config = SourcePath("tests/service/tiny_lockstep.pbtxt");
  std::string output;
  // A plan of one tiny run, written and run; then a plan with another seed range on the same directory.
  ASSERT_EQ(RunToEnd({BinPath("lcerl"), "sweep", "--config", config, "--set", "budget.counted_steps=1500", "--seeds",
                      "0", "--out", base + "/s"}), 0);
  EXPECT_EQ(Fails({BinPath("lcerl"), "sweep", "--config", config, "--set", "budget.counted_steps=1500", "--seeds",
                   "0-1", "--out", base + "/s"}, &output), 2);
  EXPECT_NE(output.find("holds another sweep"), std::string::npos) << output;
}

// The reference runner alone: killed mid-generation, or stopped by SIGTERM, then resumed. The run re-evaluates
// archive entries and gives elites exploration noise, so that their state (evaluation counts, streams) is checked
// across the checkpoint too.
std::vector<std::string> ReferenceArgs(const std::string& out) {
  return {BinPath("lcerl"), "train", "--config", SourcePath("tests/service/tiny_lockstep.pbtxt"), "--runner",
          "reference", "--set", "budget.counted_steps=4000", "--set", "checkpoint.interval_steps=1000", "--set",
          "lcerl.archive_reevaluation=true", "--set", "lcerl.elite_exploration_noise=0.1", "--out", out};
}

// The run of args, whole in base/whole, and SIGKILLed at counted step 2,600 in base/killed, then resumed there:
// the two end the same.
void ExpectKilledAndResumedEqualsWhole(const std::function<std::vector<std::string>(const std::string&)>& args,
                                       const std::string& base) {
  ASSERT_EQ(RunToEnd(args(base + "/whole")), 0);
  setenv("LCERL_TEST_REFERENCE_KILL_AT_STEP", "2600", 1);
  const int killed = RunToEnd(args(base + "/killed"));
  unsetenv("LCERL_TEST_REFERENCE_KILL_AT_STEP");
  ASSERT_EQ(killed, 128 + SIGKILL);
  ASSERT_FALSE(fs::exists(base + "/killed/final_actor.pb"));
  ASSERT_EQ(RunToEnd({BinPath("lcerl"), "train", "--resume", base + "/killed"}), 0);
  ExpectSameRun(base + "/whole", base + "/killed");
  EXPECT_NE(ReadFile(base + "/killed/logs/train.log").find("resumed from checkpoint"), std::string::npos);
}

TEST(ReferenceResume, KilledAndResumedEqualsUninterrupted) {
  ExpectKilledAndResumedEqualsWhole(ReferenceArgs, testing::FreshTempDir("sweep", "reference"));
}

TEST(ReferenceResume, SigtermCheckpointsAndExits130) {
  const std::string base = testing::FreshTempDir("sweep", "reference-term");
  ASSERT_EQ(RunToEnd(ReferenceArgs(base + "/whole")), 0);
  Subprocess run(ReferenceArgs(base + "/stopped"), /*merge_stderr=*/true);
  // Stop it once it is past the late start (at 1,334), so that the EA's state is in the checkpoint.
  while (auto line = run.ReadLine(std::chrono::seconds(60)))
    if (line->find("checkpoint 2 at counted step") != std::string::npos) break;
  kill(run.pid(), SIGTERM);
  while (run.ReadLine(std::chrono::seconds(60))) {
  }
  ASSERT_EQ(run.Wait(), 130);
  ASSERT_TRUE(AnyFile(base + "/stopped/checkpoints", "reference-"));
  ASSERT_EQ(RunToEnd({BinPath("lcerl"), "train", "--resume", base + "/stopped"}), 0);
  ExpectSameRun(base + "/whole", base + "/stopped");
}

// ERL's population in a reference checkpoint: killed mid-generation (the population's episodes under way), resumed,
// and equal to the uninterrupted run bit for bit.
std::vector<std::string> ErlArgs(const std::string& out) {
  return {BinPath("lcerl"), "train", "--config", SourcePath("deploy/configs/erl.pbtxt"), "--set",
          "budget.counted_steps=4000", "--set", "checkpoint.interval_steps=1000", "--set", "td3.start_steps=1000",
          "--set", "td3.hidden_width=64", "--set", "eval.interval_steps=1000", "--set", "eval.episodes=2", "--set",
          "erl.population_size=4", "--set", "erl.episodes_per_actor=2", "--set", "erl.elite_fraction=0.25", "--set",
          "erl.sync_period=2", "--set", "lcerl.final_eval_episodes=2", "--out", out};
}

TEST(ReferenceResume, KilledErlRunResumesToTheUninterruptedRun) {
  const std::string base = testing::FreshTempDir("sweep", "erl");
  ExpectKilledAndResumedEqualsWhole(ErlArgs, base);
  EXPECT_TRUE(fs::exists(base + "/whole/output.json"));
}

// CEM-RL's distribution in a reference checkpoint (the gradient steps start at j > 1,000, so the kill at 2,600
// falls among generations that train): resumed, equal to the uninterrupted run bit for bit.
std::vector<std::string> CemRlArgs(const std::string& out) {
  return {BinPath("lcerl"), "train", "--config", SourcePath("deploy/configs/cemrl.pbtxt"), "--set",
          "budget.counted_steps=4000", "--set", "checkpoint.interval_steps=1000", "--set",
          "cemrl.gradient_start_steps=1000", "--set", "cemrl.population_size=4", "--set", "cemrl.trained_individuals=2",
          "--set", "cemrl.parents=2", "--set", "td3.hidden_width=64", "--set", "td3.batch_size=64", "--set",
          "eval.interval_steps=1000", "--set", "eval.episodes=2", "--set", "lcerl.final_eval_episodes=2", "--out", out};
}

TEST(ReferenceResume, KilledCemRlRunResumesToTheUninterruptedRun) {
  ExpectKilledAndResumedEqualsWhole(CemRlArgs, testing::FreshTempDir("sweep", "reference-cemrl"));
}

}  // namespace
}  // namespace lcerl
