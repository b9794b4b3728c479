// Another vendor's DDS on lcerl's topics: a Cyclone DDS 0.10 program (cyclone_peer.c, types from Cyclone's idlc)
// reads lcerl's weights and worker status with the right field values, from lcerl-topics demo-publish and from a
// live run, and a Cyclone writer's STOP on lcerl/control ends a live run. Domains 157-158.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "common/dds/demo_samples.h"
#include "tests/support/paths.h"
#include "tests/support/run_files.h"
#include "tests/support/subprocess.h"

namespace lcerl {
namespace {

using namespace std::chrono_literals;
using testing::BinPath;
using testing::SourcePath;
using testing::Subprocess;

// The lines cyclone_peer printed, and its exit code.
struct PeerOutput {
  std::vector<std::string> lines;
  int exit_code = -1;
};

PeerOutput Collect(Subprocess& peer) {
  PeerOutput out;
  while (auto line = peer.ReadLine(60s)) out.lines.push_back(*line);
  out.exit_code = peer.Wait();
  return out;
}

// The first line starting with prefix, split on spaces.
std::vector<std::string> Fields(const PeerOutput& out, const std::string& prefix) {
  for (const std::string& line : out.lines)
    if (line.rfind(prefix + " ", 0) == 0) {
      std::vector<std::string> fields;
      std::istringstream in(line);
      for (std::string f; in >> f;) fields.push_back(f);
      return fields;
    }
  return {};
}

std::string Joined(const PeerOutput& out) {
  std::string all;
  for (const std::string& line : out.lines) all += line + "\n";
  return all;
}

TEST(CycloneInterop, CycloneReaderDecodesWeightsAndWorkerStatusOfLcerlTopicsDemoPublish) {
  const std::string domain = "157", run = "interop-demo-" + std::to_string(getpid());
  Subprocess publisher({BinPath("lcerl-topics"), "demo-publish", "--domain", domain, "--run-id", run, "--rate", "10",
                        "--count", "150", "--log-level", "warn"});
  Subprocess peer({BinPath("tests/cyclone_peer"), "read", domain, run, "30"}, /*merge_stderr=*/true);
  const PeerOutput out = Collect(peer);
  kill(publisher.pid(), SIGINT);
  publisher.Wait();
  ASSERT_EQ(out.exit_code, 0) << Joined(out);
  const std::vector<std::string> weights = Fields(out, "weights");
  ASSERT_EQ(weights.size(), 4u) << Joined(out);
  // The demo generator's sample of that version, summed in the same order in double as cyclone_peer does.
  const msg::ActorWeights expected = dds::DemoActorWeights(run, std::stoull(weights[1]));
  double sum = 0;
  for (float p : expected.parameters()) sum += p;
  EXPECT_EQ(std::stoull(weights[2]), expected.parameters().size());
  EXPECT_NEAR(std::stod(weights[3]), sum, 1e-5 * std::max(1.0, std::abs(sum))) << Joined(out);
  const std::vector<std::string> worker = Fields(out, "worker");
  ASSERT_EQ(worker.size(), 3u) << Joined(out);
  const msg::WorkerStatus status = dds::DemoWorkerStatus(run, std::stoull(worker[2]));
  EXPECT_EQ(worker[1], status.worker_id());
  // Cyclone's complaint before lcerl stopped announcing XTypes TypeInformation (docs/topics.md).
  EXPECT_EQ(Joined(out).find("TYPE_INFORMATION"), std::string::npos) << Joined(out);
}

TEST(CycloneInterop, CycloneReadsALiveRunAndItsStopEndsTheRun) {
  const std::string domain = "158", run = "interop-live-" + std::to_string(getpid());
  const std::string out_dir = std::filesystem::temp_directory_path().string() + "/lcerl_interop_" + run;
  std::filesystem::remove_all(out_dir);
  setenv("LCERL_MODEL_DIR", LCERL_TEST_MODEL_DIR, 0);
  // Long enough that it is still running when the STOP comes.
  auto role = [&](const std::string& bin) {
    return std::vector<std::string>{BinPath(bin), "--config", SourcePath("tests/service/tiny_lockstep.pbtxt"),
                                    "--domain", domain, "--set", "run_id=" + run, "--set", "output_dir=" + out_dir,
                                    "--set", "budget.counted_steps=300000", "--log-level", "warn"};
  };
  Subprocess learner(role("lcerl-learner"));
  Subprocess worker(role("lcerl-worker"));
  Subprocess coordinator(role("lcerl-coordinator"));
  Subprocess reader({BinPath("tests/cyclone_peer"), "read", domain, run, "60"}, /*merge_stderr=*/true);
  const PeerOutput read = Collect(reader);
  ASSERT_EQ(read.exit_code, 0) << Joined(read);
  const std::vector<std::string> weights = Fields(read, "weights");
  ASSERT_EQ(weights.size(), 4u) << Joined(read);
  // tiny_lockstep.pbtxt's Hopper actor: 11-64-64-3.
  EXPECT_EQ(std::stoull(weights[2]), 11u * 64 + 64 + 64 * 64 + 64 + 64 * 3 + 3);
  EXPECT_EQ(Fields(read, "worker").size(), 3u) << Joined(read);

  // Written once all three roles' control readers matched: a role whose reader matched later would not get it.
  Subprocess control({BinPath("tests/cyclone_peer"), "control", domain, run, "STOP", "30", "3"},
                     /*merge_stderr=*/true);
  const PeerOutput stopped = Collect(control);
  ASSERT_EQ(stopped.exit_code, 0) << Joined(stopped);
  // Every role obeys the STOP, long before the 300k budget (unobeyed, this test times out); the learner and the
  // worker end cleanly, the coordinator with its run unfinished.
  EXPECT_EQ(learner.Wait(), 0);
  EXPECT_EQ(worker.Wait(), 0);
  const int coordinator_code = coordinator.Wait();
  EXPECT_TRUE(coordinator_code == 0 || coordinator_code == 1) << coordinator_code;
  EXPECT_NE(Joined(stopped).find("control STOP written to 3 reader(s)"), std::string::npos) << Joined(stopped);
  std::filesystem::remove_all(out_dir);
}

}  // namespace
}  // namespace lcerl
