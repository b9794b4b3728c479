// `lcerl train --runner service` on one host: the launcher's run equals the reference runner's, a failing child
// is named with a non-zero exit, and SIGINT stops every child.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/paths.h"
#include "tests/support/run_files.h"
#include "tests/support/subprocess.h"

namespace lcerl {
namespace {

using namespace std::chrono_literals;
using testing::BinPath;
using testing::SourcePath;
using testing::Subprocess;

using testing::CurveWithoutWallTime;
using testing::ReadFile;

std::string TempDir(const std::string& name) { return testing::FreshTempDir("launcher", name); }

// Drains the child's output until a line contains `needle`; returns that line ("" on EOF or timeout).
std::string WaitForLine(Subprocess& child, const std::string& needle, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    auto line = child.ReadLine(1s);
    if (line && line->find(needle) != std::string::npos) return *line;
  }
  return "";
}

// `lcerl ARGS...` to its end: its exit code, and its merged output in *text.
int RunLcerl(const std::vector<std::string>& args, std::string* text) {
  std::vector<std::string> command = {BinPath("lcerl")};
  command.insert(command.end(), args.begin(), args.end());
  Subprocess child(command, /*merge_stderr=*/true);
  for (auto line = child.ReadLine(30s); line; line = child.ReadLine(30s)) *text += *line + "\n";
  return child.Wait();
}

// Processes whose command line mentions text (the launcher passes run_id=<id> to every child).
int ProcessesMentioning(const std::string& text) {
  int found = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string cmdline = ReadFile(entry.path().string() + "/cmdline");
    if (cmdline.find(text) != std::string::npos) ++found;
  }
  return found;
}

TEST(LauncherTest, ServiceRunEqualsTheReferenceRun) {
  const std::string config = SourcePath("tests/service/tiny_lockstep.pbtxt");
  const std::string service_out = TempDir("service"), reference_out = TempDir("reference");
  Subprocess service({BinPath("lcerl"), "train", "--config", config, "--out", service_out, "--domain", "175",
                      "--log-level", "warn"});
  ASSERT_EQ(service.Wait(), 0);
  Subprocess reference({BinPath("lcerl"), "train", "--config", config, "--runner", "reference", "--out",
                        reference_out, "--log-level", "warn"});
  ASSERT_EQ(reference.Wait(), 0);
  EXPECT_EQ(CurveWithoutWallTime(service_out + "/curve.csv"), CurveWithoutWallTime(reference_out + "/curve.csv"));
  EXPECT_EQ(ReadFile(service_out + "/generations.jsonl"), ReadFile(reference_out + "/generations.jsonl"));
  EXPECT_EQ(ReadFile(service_out + "/final_actor.pb"), ReadFile(reference_out + "/final_actor.pb"));
  EXPECT_FALSE(ReadFile(service_out + "/curve.csv").empty());
}

TEST(LauncherTest, FailingChildIsNamedAndTheExitIsNonZero) {
  // A bin dir with the real coordinator and learner, and a worker that dies at once.
  const std::string bin = TempDir("bin");
  std::filesystem::create_symlink(BinPath("lcerl-coordinator"), bin + "/lcerl-coordinator");
  std::filesystem::create_symlink(BinPath("lcerl-learner"), bin + "/lcerl-learner");
  { std::ofstream(bin + "/lcerl-worker") << "#!/bin/sh\necho 'worker: simulated crash' >&2\nexit 3\n"; }
  chmod((bin + "/lcerl-worker").c_str(), 0755);
  Subprocess train({BinPath("lcerl"), "train", "--config", SourcePath("tests/service/tiny_lockstep.pbtxt"), "--out",
                    TempDir("failing"), "--domain", "176", "--bin-dir", bin, "--workers", "1"},
                   /*merge_stderr=*/true);
  const std::string named = WaitForLine(train, "worker-0 (exit 3)", 60s);
  EXPECT_NE(named, "") << "the failing child was not named";
  EXPECT_EQ(train.Wait(), 1);
}

// A service run whose training diverges fails with the learner's message (what went non-finite, at which j)
// instead of waiting forever for weights that every reader drops as malformed.
TEST(LauncherTest, DivergedServiceRunFailsWithTheLearnersMessage) {
  Subprocess train({BinPath("lcerl"), "train", "--config", SourcePath("tests/service/tiny_lockstep.pbtxt"), "--set",
                    "task.forward_reward_weight=1e30", "--out", TempDir("diverged"), "--domain", "171", "--workers",
                    "1"},
                   /*merge_stderr=*/true);
  const std::string line = WaitForLine(train, "Diverged", 120s);
  EXPECT_NE(line.find("critic loss"), std::string::npos) << line;
  EXPECT_NE(line.find("j = 1000"), std::string::npos) << line;
  EXPECT_EQ(train.Wait(), 1);
}

// Arguments a new user may get wrong are invalid usage (exit 2) naming the problem, before anything starts.
TEST(LauncherTest, BadTrainArgumentsExit2NamingTheProblem) {
  const std::string dir = TempDir("config_dir");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--config", SourcePath("tests/service/tiny_lockstep.pbtxt"), "--workers", "-3"}, "service.workers"},
      {{"--config", dir}, "a directory, not a config file"},
      {{"--config", SourcePath("tests/service/tiny_lockstep.pbtxt"), "--set", "td3.actor_lr=inf"}, "td3.actor_lr"},
  };
  for (const auto& [args, expected] : cases) {
    std::vector<std::string> command = {"train", "--out", TempDir("bad_args")};
    command.insert(command.end(), args.begin(), args.end());
    std::string text;
    EXPECT_EQ(RunLcerl(command, &text), 2) << text;
    EXPECT_NE(text.find(expected), std::string::npos) << text;
  }
}

TEST(LcerlCommand, ConfigHasHelpAndNamesAnUnknownSubcommand) {
  std::string help, unknown;
  EXPECT_EQ(RunLcerl({"config", "--help"}, &help), 0) << help;
  EXPECT_NE(help.find("lcerl config print --config FILE"), std::string::npos) << help;
  EXPECT_EQ(RunLcerl({"config", "show"}, &unknown), 2) << unknown;
  EXPECT_NE(unknown.find("unknown subcommand 'show'"), std::string::npos) << unknown;
}

// A worker that does not end when the run is over (here: one that never joined and ignores SIGTERM) is stopped by
// the launcher; the completed run still exits 0, naming it in a warning.
TEST(LauncherTest, AWorkerThatOutlivesACompletedRunDoesNotFailIt) {
  const std::string bin = TempDir("stuck_bin");
  for (const char* role : {"lcerl-coordinator", "lcerl-learner"})
    std::filesystem::create_symlink(BinPath(role), bin + "/" + role);
  // The first worker started is the real one; the second never joins and ignores SIGTERM.
  {
    std::ofstream(bin + "/lcerl-worker") << "#!/bin/sh\nif mkdir '" << bin << "/first' 2>/dev/null; then exec '"
                                         << BinPath("lcerl-worker") << "' \"$@\"; fi\ntrap '' TERM\nexec sleep 600\n";
  }
  chmod((bin + "/lcerl-worker").c_str(), 0755);
  Subprocess train({BinPath("lcerl"), "train", "--config", SourcePath("tests/service/tiny_lockstep.pbtxt"), "--out",
                    TempDir("stuck"), "--domain", "173", "--bin-dir", bin, "--workers", "2"},
                   /*merge_stderr=*/true);
  const std::string warned = WaitForLine(train, "did not end after the run completed", 180s);
  EXPECT_NE(warned.find("worker-"), std::string::npos) << warned;
  EXPECT_EQ(train.Wait(), 0);
}

TEST(LauncherTest, SigintStopsEveryChild) {
  const std::string out = TempDir("sigint");
  Subprocess train({BinPath("lcerl"), "train", "--config", SourcePath("tests/service/tiny_lockstep.pbtxt"), "--set",
                    "budget.counted_steps=1000000", "--out", out, "--domain", "177"},
                   /*merge_stderr=*/true);
  // "run <run id> on domain 177: ..." once every child is started.
  const std::string started = WaitForLine(train, " on domain 177", 60s);
  ASSERT_NE(started, "");
  const size_t at = started.find("] run ") + 6;
  const std::string run_id = started.substr(at, started.find(' ', at) - at);
  ASSERT_GT(ProcessesMentioning("run_id=" + run_id), 0);
  WaitForLine(train, "generation", 60s);  // the run is under way
  // A checkpoint on request over run control (what a user types), taken at the run's next quiet point.
  Subprocess control({BinPath("lcerl-topics"), "control", "CHECKPOINT", "--run-id", run_id, "--domain", "177"});
  EXPECT_EQ(control.Wait(), 0);
  // The coordinator writes its file after the learner: its log line means checkpoint 1 is complete.
  EXPECT_NE(WaitForLine(train, "coordinator-00000001.ckpt", 60s), "") << "no checkpoint after the CHECKPOINT request";
  kill(train.pid(), SIGINT);
  EXPECT_EQ(train.Wait(), 130);
  EXPECT_EQ(ProcessesMentioning("run_id=" + run_id), 0) << "a child outlived the launcher";
  // Lockstep: the launcher asked for another checkpoint before stopping, so the run can be resumed where it was.
  EXPECT_TRUE(std::filesystem::exists(out + "/checkpoints/coordinator-00000002.ckpt"));
  EXPECT_TRUE(std::filesystem::exists(out + "/checkpoints/learner-00000002.ckpt"));
}

}  // namespace
}  // namespace lcerl
