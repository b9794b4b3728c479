// lcerl-td3-train: the embedded TD3/DDPG trainer on its own, for experiments before `lcerl train` wraps it.
#include <cstdio>

#include "common/nn/malloc_tuning.h"
#include "common/util/args.h"
#include "common/util/log.h"
#include "learner/embedded_trainer.h"

int main(int argc, char** argv) {
  lcerl::nn::TuneMallocForTraining();
  std::string task = "Hopper-v4", out, algo = "td3", log_level = "info";
  int64_t seed = 0, steps = 1'000'000, start_steps = 25'000, threads = 1, eval_interval = 5'000;
  lcerl::ArgParser parser("lcerl-td3-train", "Train TD3 or DDPG on one task in one process (sfujim/TD3 protocol).");
  parser.AddString("task", &task, "task name, e.g. Hopper-v4");
  parser.AddInt("seed", &seed, "run seed");
  parser.AddInt("steps", &steps, "counted env steps");
  parser.AddInt("start-steps", &start_steps, "uniform random steps before training");
  parser.AddInt("eval-interval", &eval_interval, "steps between evaluations");
  parser.AddInt("threads", &threads, "learner threads, 1 or 2");
  parser.AddString("algo", &algo, "td3 or ddpg");
  parser.AddString("out", &out, "output directory (curve.csv, final_actor.pb)");
  parser.AddString("log-level", &log_level, "trace|debug|info|warn|error");
  if (lcerl::Status s = parser.Parse(argc, argv); !s.ok()) return lcerl::UsageError("lcerl-td3-train", s);
  if (parser.help_requested()) {
    std::fputs(parser.Help().c_str(), stdout);
    return 0;
  }
  if (out.empty()) return lcerl::UsageError("lcerl-td3-train", lcerl::Status::InvalidArgument("--out is required"));
  if (algo != "td3" && algo != "ddpg") {
    return lcerl::UsageError("lcerl-td3-train", lcerl::Status::InvalidArgument("--algo must be td3 or ddpg"));
  }
  if (lcerl::Status s = lcerl::InitLogging("trainer", log_level); !s.ok()) return lcerl::UsageError("lcerl-td3-train", s);

  lcerl::learner::TrainerOptions options;
  options.task = task;
  options.seed = static_cast<uint64_t>(seed);
  options.total_steps = steps;
  options.start_steps = start_steps;
  options.eval_interval = eval_interval;
  options.algorithm = algo == "td3" ? lcerl::learner::Algorithm::kTd3 : lcerl::learner::Algorithm::kDdpg;
  options.td3.threads = static_cast<int>(threads);
  const lcerl::Status status = lcerl::learner::TrainEmbedded(options, out);
  if (!status.ok()) {
    std::fprintf(stderr, "lcerl-td3-train: %s\n", status.ToString().c_str());
    return status.code() == lcerl::Status::Code::kInvalidArgument || status.code() == lcerl::Status::Code::kNotFound ? 2 : 1;
  }
  return 0;
}
