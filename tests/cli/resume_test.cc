// Checkpoints and `lcerl train --resume` (docs/service.md, "Checkpoints"): a lockstep service run whose learner or
// coordinator is SIGKILLed mid-run (the roles' test hooks raise a real SIGKILL at a given j) and then resumed ends
// with the same learning curve, generations and final actor as an uninterrupted run, bit for bit; a truncated or
// byte-flipped newest checkpoint is refused with an error naming the file and the previous one is used, and so is
// one under a valid CRC whose contents do not make sense (a non-finite fitness, a non-finite transition).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "common/io/checkpoint_file.h"
#include "coordinator/coordinator_state.pb.h"
#include "learner/learner_state.pb.h"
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

std::string TempDir(const std::string& name) { return testing::FreshTempDir("resume", name); }

const char kConfig[] = "tests/service/tiny_lockstep.pbtxt";

// ERL's sets of the tiny config (a population of 4, 2 episodes each), for its runs through the service.
const std::vector<std::string> kErlSets = {"algorithm=ERL", "erl.population_size=4", "erl.episodes_per_actor=2",
                                           "erl.elite_fraction=0.25", "erl.sync_period=2"};

// The uninterrupted run every resumed run must equal: the reference runner's run of the tiny config with these
// sets (the service equals it, tested in tests/service and tests/launcher).
const std::string& UninterruptedRun(const std::vector<std::string>& sets = {}) {
  static std::map<std::vector<std::string>, std::string> dirs;
  auto [it, fresh] = dirs.try_emplace(sets);
  if (fresh) {
    it->second = TempDir("uninterrupted" + std::to_string(dirs.size()));
    std::vector<std::string> args{BinPath("lcerl"), "train", "--config", SourcePath(kConfig), "--runner", "reference",
                                  "--out", it->second, "--log-level", "warn"};
    for (const std::string& set : sets) args.insert(args.end(), {"--set", set});
    Subprocess reference(args);
    EXPECT_EQ(reference.Wait(), 0);
  }
  return it->second;
}

void ExpectSameAsUninterrupted(const std::string& out, const std::vector<std::string>& sets = {}) {
  const std::string& ref = UninterruptedRun(sets);
  const std::string curve = CurveWithoutWallTime(out + "/curve.csv");
  EXPECT_EQ(curve, CurveWithoutWallTime(ref + "/curve.csv"));
  EXPECT_EQ(std::count(curve.begin(), curve.end(), '\n'), 5) << "header and rows at 0, 1000, 2000, 3000";
  EXPECT_EQ(ReadFile(out + "/generations.jsonl"), ReadFile(ref + "/generations.jsonl"));
  EXPECT_EQ(ReadFile(out + "/final_actor.pb"), ReadFile(ref + "/final_actor.pb"));
  EXPECT_FALSE(ReadFile(out + "/final_actor.pb").empty());
  EXPECT_EQ(ReadFile(out + "/best_archive_actor.pb"), ReadFile(ref + "/best_archive_actor.pb"));
  EXPECT_FALSE(ReadFile(out + "/best_archive_actor.pb").empty());
}

// `lcerl train --runner service` of the tiny config with a checkpoint every checkpoint_interval counted steps, the
// given role killing itself at j = kill_at. Returns the launcher's exit code and its merged output.
int RunKilled(const std::string& out, const char* hook, int kill_at, int domain, std::string* output,
              int checkpoint_interval = 1000, const std::vector<std::string>& sets = {}) {
  setenv(hook, std::to_string(kill_at).c_str(), 1);
  std::vector<std::string> args = {BinPath("lcerl"), "train", "--config", SourcePath(kConfig), "--set",
                                   "checkpoint.interval_steps=" + std::to_string(checkpoint_interval),
                                   "--runner", "service", "--out", out, "--domain", std::to_string(domain),
                                   "--log-level", "info"};
  for (const std::string& set : sets) args.insert(args.end(), {"--set", set});
  Subprocess train(args, /*merge_stderr=*/true);
  unsetenv(hook);
  for (auto line = train.ReadLine(120s); line; line = train.ReadLine(120s)) *output += *line + "\n";
  return train.Wait();
}

int Resume(const std::string& out, int domain, std::string* output) {
  Subprocess train({BinPath("lcerl"), "train", "--resume", out, "--domain", std::to_string(domain), "--log-level", "info"},
                   /*merge_stderr=*/true);
  for (auto line = train.ReadLine(120s); line; line = train.ReadLine(120s)) *output += *line + "\n";
  return train.Wait();
}

// metrics/<role>.csv without its times (the wall_time column, the wall_seconds rows): the same rows in the same
// order <=> the same metrics.
std::string MetricsWithoutWallTime(const std::string& run, const std::string& role) {
  std::istringstream in(ReadFile(run + "/metrics/" + role + ".csv"));
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (line.find("wall_seconds") == std::string::npos) out += line.substr(line.find(',') + 1) + "\n";
  return out;
}

// (step, tag) pairs of the eval/* rows that appear more than once in metrics/<role>.csv, as "step tag" lines.
std::string RepeatedEvalRows(const std::string& run, const std::string& role) {
  std::istringstream in(MetricsWithoutWallTime(run, role));
  std::map<std::string, int> seen;
  std::string repeated;
  for (std::string line; std::getline(in, line);) {
    const std::string key = line.substr(0, line.rfind(','));  // step,tag
    if (key.find(",eval/") != std::string::npos && ++seen[key] == 2) repeated += key + "\n";
  }
  return repeated;
}

int LaunchLines(const std::string& out) {
  const std::string launches = ReadFile(out + "/launches.jsonl");
  return static_cast<int>(std::count(launches.begin(), launches.end(), '\n'));
}

TEST(ResumeTest, KilledLearnerResumesToTheUninterruptedRun) {
  const std::string out = TempDir("learner");
  std::string first, second;
  ASSERT_NE(RunKilled(out, "LCERL_TEST_LEARNER_KILL_AT_STEP", 2500, 190, &first), 0) << first;
  EXPECT_NE(first.find("learner (exit 137)"), std::string::npos) << "the killed learner is not named:\n" << first;
  EXPECT_FALSE(std::filesystem::exists(out + "/final_actor.pb"));
  ASSERT_EQ(Resume(out, 190, &second), 0) << second;
  EXPECT_NE(second.find("resumed from checkpoint"), std::string::npos) << second;
  ExpectSameAsUninterrupted(out);
  // The evaluations between the checkpoint and the kill are in the metrics once, as in curve.csv.
  EXPECT_NE(MetricsWithoutWallTime(out, "coordinator").find(",eval/"), std::string::npos);
  EXPECT_EQ(RepeatedEvalRows(out, "coordinator"), "");
  EXPECT_EQ(LaunchLines(out), 2);
  EXPECT_TRUE(std::filesystem::exists(out + "/logs/learner.log"));
}

TEST(ResumeTest, KilledCoordinatorResumesToTheUninterruptedRun) {
  const std::string out = TempDir("coordinator");
  std::string first, second;
  ASSERT_NE(RunKilled(out, "LCERL_TEST_COORDINATOR_KILL_AT_STEP", 2500, 191, &first), 0) << first;
  EXPECT_NE(first.find("coordinator (exit 137)"), std::string::npos) << first;
  ASSERT_EQ(Resume(out, 191, &second), 0) << second;
  ExpectSameAsUninterrupted(out);
}

// With the paper's shape (delta 0.2, a checkpoint every 50k) the checkpoints before the EA starts are most of a
// run's first fifth: one taken there (j >= 500, gate at 1,000) resumes too, though no generation has shown the
// coordinator the actor's shape yet.
TEST(ResumeTest, KilledBeforeTheGateResumesFromALateStartCheckpoint) {
  const std::string out = TempDir("late_start");
  std::string first, second;
  ASSERT_NE(RunKilled(out, "LCERL_TEST_LEARNER_KILL_AT_STEP", 900, 172, &first, /*checkpoint_interval=*/500), 0)
      << first;
  ASSERT_NE(first.find("checkpoint 1 at j = "), std::string::npos) << first;
  ASSERT_EQ(Resume(out, 172, &second), 0) << second;
  EXPECT_NE(second.find("resumed from checkpoint 1"), std::string::npos) << second;
  ExpectSameAsUninterrupted(out);
}

// Damages the newest checkpoint of `role` in out: truncated by `cut` bytes, or with `flip` bytes inverted in
// the middle.
std::string Damage(const std::string& out, const std::string& role, bool truncate) {
  std::string newest;
  for (const auto& e : std::filesystem::directory_iterator(out + "/checkpoints")) {
    const std::string name = e.path().filename().string();
    if (name.rfind(role + "-", 0) == 0 && name > std::filesystem::path(newest).filename().string())
      newest = e.path().string();
  }
  if (newest.empty()) return "";
  std::string bytes = ReadFile(newest);
  if (truncate) {
    bytes.resize(bytes.size() / 2);
  } else {
    for (size_t i = bytes.size() / 2; i < bytes.size() / 2 + 8; ++i) bytes[i] = static_cast<char>(~bytes[i]);
  }
  std::ofstream(newest, std::ios::binary | std::ios::trunc) << bytes;
  return newest;
}

TEST(ResumeTest, TruncatedCoordinatorCheckpointFallsBackToThePreviousOne) {
  const std::string out = TempDir("truncated");
  std::string first, second;
  ASSERT_NE(RunKilled(out, "LCERL_TEST_LEARNER_KILL_AT_STEP", 2900, 192, &first), 0) << first;
  const std::string damaged = Damage(out, "coordinator", /*truncate=*/true);
  ASSERT_NE(damaged, "");
  ASSERT_EQ(Resume(out, 192, &second), 0) << second;
  EXPECT_NE(second.find(damaged), std::string::npos) << "the damaged file is not named:\n" << second;
  EXPECT_NE(second.find("resumed from checkpoint 1"), std::string::npos) << second;
  ExpectSameAsUninterrupted(out);
}

TEST(ResumeTest, FlippedBytesInTheLearnerCheckpointFallBackToThePreviousOne) {
  const std::string out = TempDir("flipped");
  std::string first, second;
  ASSERT_NE(RunKilled(out, "LCERL_TEST_LEARNER_KILL_AT_STEP", 2900, 193, &first), 0) << first;
  const std::string damaged = Damage(out, "learner", /*truncate=*/false);
  ASSERT_NE(damaged, "");
  ASSERT_EQ(Resume(out, 193, &second), 0) << second;
  EXPECT_NE(second.find(damaged), std::string::npos) << "the damaged file is not named:\n" << second;
  EXPECT_NE(second.find("CRC"), std::string::npos) << second;
  EXPECT_NE(second.find("resumed from checkpoint 1"), std::string::npos) << second;
  ExpectSameAsUninterrupted(out);
}

// Rewrites the newest checkpoint of `role` in out (its state a State message) with edit applied to its state
// and arrays, framed anew: a valid CRC over contents that do not make sense. Returns the file's path ("" if there
// is none, or it did not read).
template <typename State>
std::string Tamper(const std::string& out, const std::string& role,
                   const std::function<void(State*, io::CheckpointContents*)>& edit) {
  const std::vector<uint64_t> sequences = io::ListCheckpoints(out + "/checkpoints", role);
  if (sequences.empty()) return "";
  const std::string path = io::CheckpointPath(out + "/checkpoints", role, sequences.back());
  auto contents = io::ReadCheckpointFile(path, role, sequences.back());
  State state;
  if (!contents.ok() || !state.ParseFromString(contents->state)) return "";
  edit(&state, &*contents);
  std::vector<io::CheckpointBlob> blobs;
  for (int i = 0; i < contents->header.blob_names_size(); ++i)
    blobs.push_back({contents->header.blob_names(i), contents->blobs[i]});
  if (!io::WriteCheckpointFile(path, contents->header, state, blobs).ok()) return "";
  return path;
}

TEST(ResumeTest, ACoordinatorCheckpointThatDoesNotMakeSenseUnderAValidCrcFallsBackToThePreviousOne) {
  const std::string out = TempDir("tampered_coordinator");
  std::string first, second;
  ASSERT_NE(RunKilled(out, "LCERL_TEST_LEARNER_KILL_AT_STEP", 2900, 187, &first), 0) << first;
  const std::string tampered =
      Tamper<coordinator::CoordinatorState>(out, "coordinator", [](coordinator::CoordinatorState* state,
                                                                    io::CheckpointContents*) {
        ASSERT_GT(state->driver().archive_size(), 0);
        state->mutable_driver()->mutable_archive(0)->set_fitness(std::nan(""));
      });
  ASSERT_NE(tampered, "");
  ASSERT_EQ(Resume(out, 187, &second), 0) << second;
  EXPECT_NE(second.find(tampered), std::string::npos) << "the tampered file is not named:\n" << second;
  EXPECT_NE(second.find("has fitness nan"), std::string::npos) << second;
  EXPECT_NE(second.find("resumed from checkpoint 1"), std::string::npos) << second;
  ExpectSameAsUninterrupted(out);
}

TEST(ResumeTest, ALearnerCheckpointWithANonFiniteTransitionUnderAValidCrcFallsBackToThePreviousOne) {
  const std::string out = TempDir("tampered_learner");
  std::string first, second;
  ASSERT_NE(RunKilled(out, "LCERL_TEST_LEARNER_KILL_AT_STEP", 2900, 167, &first), 0) << first;
  const std::string tampered =
      Tamper<learner::LearnerServiceState>(out, "learner", [](learner::LearnerServiceState*, io::CheckpointContents* c) {
    for (int i = 0; i < c->header.blob_names_size(); ++i) {
      if (c->header.blob_names(i) != "replay.reward") continue;
      const float inf = std::numeric_limits<float>::infinity();
      ASSERT_GE(c->blobs[i].size(), 8 * sizeof(float));
      std::memcpy(c->blobs[i].data() + 7 * sizeof(float), &inf, sizeof(float));
      return;
    }
    FAIL() << "no replay.reward array";
  });
  ASSERT_NE(tampered, "");
  ASSERT_EQ(Resume(out, 167, &second), 0) << second;
  EXPECT_NE(second.find("replay.reward[7] is inf"), std::string::npos) << second;
  EXPECT_NE(second.find("resumed from checkpoint 1"), std::string::npos) << second;
  ExpectSameAsUninterrupted(out);
}

// ERL through the service: a killed learner or coordinator resumes from a checkpoint taken at the top of a
// generation (ERL's one quiescent point) to the uninterrupted run, and `lcerl train --resume` finds the service's
// checkpoints without being told the runner (ERL's default is the reference runner). Before the learner's resume,
// the newest coordinator checkpoint is given a population of another size under a valid CRC: refused, naming the
// file and what is wrong, and the one before it is used.
TEST(ResumeTest, KilledErlLearnerInTheServiceResumesPastATamperedPopulationToTheUninterruptedRun) {
  const std::string out = TempDir("erl_learner");
  std::string first, second;
  ASSERT_NE(RunKilled(out, "LCERL_TEST_LEARNER_KILL_AT_STEP", 2500, 207, &first, 500, kErlSets), 0) << first;
  EXPECT_NE(first.find("learner (exit 137)"), std::string::npos) << first;
  ASSERT_NE(first.find("checkpoint 2 at j = "), std::string::npos) << "two checkpoints before the kill:\n" << first;
  const std::string tampered =
      Tamper<coordinator::CoordinatorState>(out, "coordinator", [](coordinator::CoordinatorState* state,
                                                                    io::CheckpointContents*) {
        ASSERT_EQ(state->erl_driver().population_size(), 4);
        state->mutable_erl_driver()->mutable_population()->RemoveLast();
      });
  ASSERT_NE(tampered, "");
  ASSERT_EQ(Resume(out, 207, &second), 0) << second;
  EXPECT_NE(second.find(tampered), std::string::npos) << "the tampered file is not named:\n" << second;
  EXPECT_NE(second.find("3 individuals and 4 origins, the run has 4"), std::string::npos) << second;
  EXPECT_NE(second.find("resumed from checkpoint"), std::string::npos) << second;
  ExpectSameAsUninterrupted(out, kErlSets);
  EXPECT_TRUE(io::ListCheckpoints(out + "/checkpoints", "reference").empty()) << "resumed in the reference runner";
}

TEST(ResumeTest, KilledErlCoordinatorInTheServiceResumesToTheUninterruptedRun) {
  const std::string out = TempDir("erl_coordinator");
  std::string first, second;
  ASSERT_NE(RunKilled(out, "LCERL_TEST_COORDINATOR_KILL_AT_STEP", 2000, 208, &first, 1000, kErlSets), 0) << first;
  EXPECT_NE(first.find("coordinator (exit 137)"), std::string::npos) << first;
  ASSERT_NE(first.find("checkpoint 1 at j = "), std::string::npos) << first;
  ASSERT_EQ(Resume(out, 208, &second), 0) << second;
  EXPECT_NE(second.find("resumed from checkpoint 1"), std::string::npos) << second;
  ExpectSameAsUninterrupted(out, kErlSets);
}

// The embedded trainer (the baselines' runner) of a config: killed at step 3,000 of 4,000 with a checkpoint every
// 1,000 steps (taken where an episode ends), resumed, it ends with the uninterrupted run's curve and final actor.
void ExpectKilledTrainerResumesToTheUninterruptedRun(const std::string& config, const std::string& name) {
  auto train = [&config](const std::string& out, const std::vector<std::string>& extra, std::string* output) {
    std::vector<std::string> args{BinPath("lcerl"), "train", "--config", SourcePath(config), "--out", out,
                                  "--log-level", "info"};
    for (const char* set : {"budget.counted_steps=4000", "td3.start_steps=1000", "td3.hidden_width=64",
                            "eval.interval_steps=500", "eval.episodes=2", "checkpoint.interval_steps=1000"})
      args.insert(args.end(), {"--set", set});
    args.insert(args.end(), extra.begin(), extra.end());
    Subprocess p(args, /*merge_stderr=*/true);
    for (auto line = p.ReadLine(120s); line; line = p.ReadLine(120s)) *output += *line + "\n";
    return p.Wait();
  };
  const std::string whole = TempDir(name + "-whole"), killed = TempDir(name + "-killed");
  std::string log;
  ASSERT_EQ(train(whole, {}, &log), 0) << log;
  // Killed after the evaluation at 2,500 and before the checkpoint at 3,000: that row is written twice.
  setenv("LCERL_TEST_TRAINER_KILL_AT_STEP", "2900", 1);
  log.clear();
  EXPECT_NE(train(killed, {}, &log), 0) << log;
  unsetenv("LCERL_TEST_TRAINER_KILL_AT_STEP");
  EXPECT_FALSE(std::filesystem::exists(killed + "/final_actor.pb"));
  std::string resumed;
  Subprocess resume({BinPath("lcerl"), "train", "--resume", killed, "--log-level", "info"}, /*merge_stderr=*/true);
  for (auto line = resume.ReadLine(120s); line; line = resume.ReadLine(120s)) resumed += *line + "\n";
  ASSERT_EQ(resume.Wait(), 0) << resumed;
  EXPECT_NE(resumed.find("resumed from checkpoint 2"), std::string::npos) << resumed;
  EXPECT_EQ(CurveWithoutWallTime(killed + "/curve.csv"), CurveWithoutWallTime(whole + "/curve.csv"));
  // The metrics too: cut back to the checkpoint on resume, so the row at 2,500 is there once.
  EXPECT_NE(MetricsWithoutWallTime(whole, "trainer").find("2500,eval/"), std::string::npos);
  EXPECT_EQ(MetricsWithoutWallTime(killed, "trainer"), MetricsWithoutWallTime(whole, "trainer"));
  EXPECT_EQ(ReadFile(killed + "/final_actor.pb"), ReadFile(whole + "/final_actor.pb"));
  EXPECT_FALSE(ReadFile(whole + "/final_actor.pb").empty());
  // The in-process run's log is kept in the run directory, both launches of the killed run in one file.
  const std::string log_file = ReadFile(killed + "/logs/train.log");
  EXPECT_NE(log_file.find("checkpoint 2 at step"), std::string::npos) << log_file;
  EXPECT_NE(log_file.find("resumed from checkpoint 2"), std::string::npos) << log_file;
}

TEST(ResumeTest, KilledTd3TrainerResumesToTheUninterruptedRun) {
  ExpectKilledTrainerResumesToTheUninterruptedRun("deploy/configs/td3.pbtxt", "td3");
}

TEST(ResumeTest, KilledSacTrainerResumesToTheUninterruptedRun) {
  ExpectKilledTrainerResumesToTheUninterruptedRun("deploy/configs/sac.pbtxt", "sac");
}

TEST(ResumeTest, ResumeRefusesADirectoryWithoutARunAndANewRunRefusesToOverwrite) {
  const std::string empty = TempDir("empty");
  Subprocess resume({BinPath("lcerl"), "train", "--resume", empty}, /*merge_stderr=*/true);
  std::string text;
  for (auto line = resume.ReadLine(30s); line; line = resume.ReadLine(30s)) text += *line + "\n";
  EXPECT_EQ(resume.Wait(), 2);
  EXPECT_NE(text.find(empty + "/config.pbtxt"), std::string::npos) << text;

  Subprocess again({BinPath("lcerl"), "train", "--config", SourcePath(kConfig), "--runner", "reference", "--out",
                    UninterruptedRun()},
                   /*merge_stderr=*/true);
  text.clear();
  for (auto line = again.ReadLine(30s); line; line = again.ReadLine(30s)) text += *line + "\n";
  EXPECT_EQ(again.Wait(), 2);
  EXPECT_NE(text.find("--overwrite"), std::string::npos) << text;

  // A run that took no checkpoint (here an async one) cannot be continued: a usage error that says so.
  const std::string async_run = TempDir("async");
  {
    std::ofstream(async_run + "/config.pbtxt") << "algorithm: LCERL\nservice { mode: ASYNC }\n";
  }
  Subprocess async_resume({BinPath("lcerl"), "train", "--resume", async_run}, /*merge_stderr=*/true);
  text.clear();
  for (auto line = async_resume.ReadLine(30s); line; line = async_resume.ReadLine(30s)) text += *line + "\n";
  EXPECT_EQ(async_resume.Wait(), 2);
  EXPECT_NE(text.find("no checkpoint"), std::string::npos) << text;
}

// `--runner service` for an algorithm the service does not run, or in a mode it does not run it in, is a usage
// error that says why, before anything is written or started.
TEST(ResumeTest, TrainRefusesAServiceRunOfAnAlgorithmOrModeItDoesNotRunSayingWhy) {
  struct Refused {
    const char* config;
    const char* mode;
    const char* says;
  };
  for (const Refused& r : {Refused{"cemrl", "lockstep", "CEMRL runs in the reference runner"},
                           Refused{"td3", "lockstep", "TD3 runs in the embedded trainer"},
                           Refused{"erl", "async", "ERL needs service.mode LOCKSTEP"}}) {
    const std::string out = TempDir(std::string("refused-") + r.config);
    const std::string says = r.says;
    const std::string config = SourcePath(std::string("deploy/configs/") + r.config + ".pbtxt");
    Subprocess train({BinPath("lcerl"), "train", "--config", config, "--runner", "service", "--mode", r.mode, "--out",
                      out},
                     /*merge_stderr=*/true);
    std::string text;
    for (auto line = train.ReadLine(30s); line; line = train.ReadLine(30s)) text += *line + "\n";
    EXPECT_EQ(train.Wait(), 2) << text;
    EXPECT_NE(text.find(says), std::string::npos) << text;
    EXPECT_FALSE(std::filesystem::exists(out + "/config.pbtxt")) << r.config;
  }
}

// The first cell of every data line of a CSV file (curve.csv's step), or the value after "key": of every line
// of a JSON-lines file, as numbers in file order.
std::vector<int64_t> CurveSteps(const std::string& path) {
  std::istringstream in(ReadFile(path));
  std::vector<int64_t> steps;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) steps.push_back(std::stoll(line.substr(0, line.find(','))));
  return steps;
}
std::vector<int64_t> JsonLinesInts(const std::string& path, const std::string& key) {
  std::istringstream in(ReadFile(path));
  std::vector<int64_t> values;
  for (std::string line; std::getline(in, line);) values.push_back(testing::JsonInt(line, key));
  return values;
}

// An async run is not bit-exact by nature (what the learner has trained on when a generation starts depends on
// timing), so a resumed one is checked for what it keeps: j and the updates come out exactly as in an
// uninterrupted async run (one update per counted step after the warm-up: nothing applied twice, nothing
// lost), every elite transition expected was applied once, and the curve and the generations hold each step and
// each generation once, in order.
void ExpectAsyncRunComplete(const std::string& out, const std::string& second, int64_t budget = 3000) {
  EXPECT_NE(second.find("resumed from checkpoint"), std::string::npos) << second;
  const std::string json = ReadFile(out + "/service.json");
  EXPECT_EQ(testing::JsonInt(json, "learner_counted_steps"), budget) << json;
  EXPECT_EQ(testing::JsonInt(json, "learner_updates"), budget - 1000 + 1) << json;  // from j = 1,000 on
  EXPECT_GT(testing::JsonInt(json, "elite_transitions_applied"), 0) << json;
  EXPECT_EQ(testing::JsonInt(json, "elite_transitions_applied"), testing::JsonInt(json, "elite_transitions_expected"))
      << json;
  std::vector<int64_t> rows;
  for (int64_t j = 0; j <= budget; j += 1000) rows.push_back(j);
  EXPECT_EQ(CurveSteps(out + "/curve.csv"), rows);
  const std::vector<int64_t> generations = JsonLinesInts(out + "/generations.jsonl", "generation");
  ASSERT_GE(generations.size(), 1u);
  for (size_t g = 0; g < generations.size(); ++g) EXPECT_EQ(generations[g], static_cast<int64_t>(g));
  const std::vector<int64_t> starts = JsonLinesInts(out + "/generations.jsonl", "counted_steps");
  EXPECT_TRUE(std::is_sorted(starts.begin(), starts.end()));
  EXPECT_EQ(RepeatedEvalRows(out, "coordinator"), "");
  EXPECT_FALSE(ReadFile(out + "/final_actor.pb").empty());
}

TEST(ResumeTest, KilledAsyncLearnerResumesWithNothingLostOrAppliedTwice) {
  const std::string out = TempDir("async_learner");
  std::string first, second;
  // The side thread on: its measurements in flight at the checkpoint must not be lost either. A checkpoint every
  // 500 steps: the first is taken before the gate opens (the loop turns after every RL episode there), long
  // before the kill.
  ASSERT_NE(RunKilled(out, "LCERL_TEST_LEARNER_KILL_AT_STEP", 2500, 203, &first, 500,
                      {"service.mode=ASYNC", "service.side_thread=SIDE_THREAD_ON"}),
            0)
      << first;
  EXPECT_NE(first.find("learner (exit 137)"), std::string::npos) << first;
  ASSERT_NE(first.find("checkpoint 1 at j = "), std::string::npos) << first;
  ASSERT_EQ(Resume(out, 203, &second), 0) << second;
  ExpectAsyncRunComplete(out, second);
}

TEST(ResumeTest, KilledAsyncCoordinatorResumesWithNothingLostOrAppliedTwice) {
  const std::string out = TempDir("async_coordinator");
  std::string first, second;
  // At the first turn of the loop from j = 2,500 (before a checkpoint due there): the generations since the
  // checkpoint before are redone. A budget of 6,000: the loop surely turns between 2,500 and the budget.
  ASSERT_NE(RunKilled(out, "LCERL_TEST_COORDINATOR_KILL_AT_STEP", 2500, 204, &first, 1000,
                      {"service.mode=ASYNC", "budget.counted_steps=6000"}),
            0)
      << first;
  EXPECT_NE(first.find("coordinator (exit 137)"), std::string::npos) << first;
  ASSERT_NE(first.find("checkpoint 1 at j = "), std::string::npos) << first;
  ASSERT_EQ(Resume(out, 204, &second), 0) << second;
  ExpectAsyncRunComplete(out, second, 6000);
}

// `lcerl train` (or its --resume) until the first generation is done, then Ctrl-C: the launcher asks for a
// checkpoint and stops (exit 130). Returns the output.
std::string InterruptAfterAGeneration(std::vector<std::string> args) {
  Subprocess train(args, /*merge_stderr=*/true);
  std::string output;
  for (auto line = train.ReadLine(120s); line; line = train.ReadLine(120s)) {
    output += *line + "\n";
    if (line->find(" done: j = ") != std::string::npos) break;  // "generation <g> done: j = ..."
  }
  EXPECT_NE(output.find(" done: j = "), std::string::npos) << output;
  kill(train.pid(), SIGINT);
  for (auto line = train.ReadLine(120s); line; line = train.ReadLine(120s)) output += *line + "\n";
  EXPECT_EQ(train.Wait(), 130) << output;
  return output;
}

// What a user does: Ctrl-C of an async `lcerl train`, --resume, Ctrl-C again (the resumed process's first
// request must be honoured too), --resume to the end.
TEST(ResumeTest, InterruptedAsyncRunResumesWhereItStopped) {
  const std::string out = TempDir("async_interrupted");
  const std::string domain = "205";
  const std::string first =
      InterruptAfterAGeneration({BinPath("lcerl"), "train", "--config", SourcePath(kConfig), "--set",
                                 "service.mode=ASYNC", "--set", "budget.counted_steps=12000", "--out", out,
                                 "--domain", domain, "--log-level", "info"});
  ASSERT_NE(first.find("checkpoint 1 written: resume with lcerl train --resume"), std::string::npos) << first;
  const std::string again = InterruptAfterAGeneration(
      {BinPath("lcerl"), "train", "--resume", out, "--domain", domain, "--log-level", "info"});
  ASSERT_NE(again.find("resumed from checkpoint 1"), std::string::npos) << again;
  ASSERT_NE(again.find("checkpoint 2 written: resume with lcerl train --resume"), std::string::npos) << again;
  std::string last;
  ASSERT_EQ(Resume(out, 205, &last), 0) << last;
  EXPECT_NE(last.find("resumed from checkpoint 2"), std::string::npos) << last;
  ExpectAsyncRunComplete(out, last, 12000);
}

}  // namespace
}  // namespace lcerl
