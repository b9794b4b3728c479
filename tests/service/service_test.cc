// The lockstep service against the reference runner: the same config and seed give the same curve.csv (every
// column but wall_seconds), generations.jsonl and final_actor.pb, byte for byte, with 2 and with 3 workers.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/config/config.h"
#include "deploy/reference/reference_runner.h"
#include "tests/support/paths.h"
#include "tests/support/subprocess.h"

namespace lcerl {
namespace {

using testing::BinPath;
using testing::SourcePath;
using testing::Subprocess;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// curve.csv without its wall_seconds column (the third).
std::string CurveWithoutWall(const std::string& path) {
  std::istringstream in(ReadFile(path));
  std::string line, out;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream cells_in(line);
    for (std::string c; std::getline(cells_in, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    for (size_t i = 0; i < cells.size(); ++i)
      if (i != 2) out += cells[i] + ",";
    out += "\n";
  }
  return out;
}

std::string TempDir(const std::string& name) {
  const std::string dir = std::filesystem::temp_directory_path().string() + "/lcerl_service_test_" +
                          std::to_string(getpid()) + "_" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

const std::string& ReferenceDir() {
  static const std::string dir = [] {
    const std::string out = TempDir("reference");
    setenv("LCERL_MODEL_DIR", LCERL_TEST_MODEL_DIR, /*overwrite=*/0);  // the reference runs in this process
    auto config = config::LoadRunConfig(SourcePath("tests/service/tiny_lockstep.pbtxt"), {});
    EXPECT_TRUE(config.ok()) << config.status().ToString();
    const Status s = reference::RunReference(*config, out);
    EXPECT_TRUE(s.ok()) << s.ToString();
    return out;
  }();
  return dir;
}

// Runs coordinator, learner and `workers` workers as separate processes; returns the coordinator's exit code.
int RunService(int workers, int domain, const std::string& out) {
  const std::string config = SourcePath("tests/service/tiny_lockstep.pbtxt");
  const std::string run = "service-test-" + std::to_string(getpid()) + "-" + std::to_string(domain);
  auto args = [&](const std::string& bin) {
    return std::vector<std::string>{BinPath(bin), "--config", config, "--domain", std::to_string(domain),
                                    "--set", "run_id=" + run, "--set", "output_dir=" + out, "--log-level", "warn"};
  };
  Subprocess learner(args("lcerl-learner"));
  std::vector<std::unique_ptr<Subprocess>> pool;
  for (int i = 0; i < workers; ++i) pool.push_back(std::make_unique<Subprocess>(args("lcerl-worker")));
  Subprocess coordinator(args("lcerl-coordinator"));
  const int code = coordinator.Wait();
  // The coordinator's STOP ends the others with 0.
  EXPECT_EQ(learner.Wait(), 0);
  for (auto& w : pool) EXPECT_EQ(w->Wait(), 0);
  return code;
}

void ExpectSameAsReference(const std::string& out) {
  const std::string& ref = ReferenceDir();
  EXPECT_EQ(CurveWithoutWall(out + "/curve.csv"), CurveWithoutWall(ref + "/curve.csv"));
  EXPECT_EQ(ReadFile(out + "/generations.jsonl"), ReadFile(ref + "/generations.jsonl"));
  const std::string actor = ReadFile(out + "/final_actor.pb");
  EXPECT_FALSE(actor.empty());
  EXPECT_EQ(actor, ReadFile(ref + "/final_actor.pb"));
  // The run had generations, so the comparison covers the EA path, not just TD3.
  const std::string generations = ReadFile(ref + "/generations.jsonl");
  EXPECT_GT(std::count(generations.begin(), generations.end(), '\n'), 1);
}

TEST(ServiceLockstep, TwoWorkersMatchReferenceBitForBit) {
  const std::string out = TempDir("two");
  ASSERT_EQ(RunService(2, 171, out), 0);
  ExpectSameAsReference(out);
}

TEST(ServiceLockstep, ThreeWorkersMatchReferenceBitForBit) {
  const std::string out = TempDir("three");
  ASSERT_EQ(RunService(3, 172, out), 0);
  ExpectSameAsReference(out);
}

}  // namespace
}  // namespace lcerl
