// lcerl-bench td3 and lcerl-bench sac: TD3's or SAC's updates/s on random data for given sizes, the GFLOP/s that
// implies, and the time of one single-sample actor inference (TD3: pi(s); SAC: a sample of its policy). Median of
// --reps repetitions of about --seconds each.
#include <algorithm>
#include <chrono>
#include <string>
#include <type_traits>
#include <cstdio>
#include <vector>

#include "common/nn/malloc_tuning.h"
#include "common/util/args.h"
#include "learner/sac.h"
#include "learner/td3.h"
#include "tests/bench/benches.h"

namespace lcerl::bench {
namespace {

using Clock = std::chrono::steady_clock;

// GEMM flops (2 m n k) of a forward pass, of the weight gradients, and of the input gradients of layers > 0
// (the first layer's input gradient is skipped or only a few columns wide).
struct PassFlops {
  double forward = 0, weight_grad = 0, hidden_input_grad = 0;
};
PassFlops FlopsOf(const nn::MlpShape& shape, int rows) {
  PassFlops f;
  for (int l = 0; l < shape.num_layers(); ++l) {
    const double layer = 2.0 * rows * shape.sizes[l] * shape.sizes[l + 1];
    f.forward += layer;
    f.weight_grad += layer;
    if (l > 0) f.hidden_input_grad += layer;
  }
  return f;
}

// Per update, as learner/td3.cc does it: targets (target actor + each target critic forward), each critic's
// forward + backward, and every policy_delay-th update the actor's forward/backward through critic 1.
double FlopsPerUpdate(const learner::Td3& td3) {
  const learner::Td3Options& o = td3.options();
  const PassFlops actor = FlopsOf(td3.actor_shape(), o.batch_size);
  const PassFlops critic = FlopsOf(td3.critic_shape(), o.batch_size);
  const double action_columns = 2.0 * o.batch_size * td3.critic_shape().sizes[1] * o.act_dim;
  const double targets = actor.forward + o.num_critics * critic.forward;
  const double critics = o.num_critics * (critic.forward + critic.weight_grad + critic.hidden_input_grad);
  const double actor_step = actor.forward + critic.forward + critic.hidden_input_grad + action_columns +
                            actor.weight_grad + actor.hidden_input_grad;
  return targets + critics + actor_step / o.policy_delay;
}

// Per update, as learner/sac.cc does it: targets (the online actor on s' + both target critics), both critics'
// forward + backward, and, every update, the actor's forward/backward through both critics.
double FlopsPerUpdate(const learner::Sac& sac) {
  const learner::SacOptions& o = sac.options();
  const PassFlops actor = FlopsOf(sac.actor_shape(), o.batch_size);
  const PassFlops critic = FlopsOf(sac.critic_shape(), o.batch_size);
  const double action_columns = 2.0 * o.batch_size * sac.critic_shape().sizes[1] * o.act_dim;
  const double targets = actor.forward + 2 * critic.forward;
  const double critics = 2 * (critic.forward + critic.weight_grad + critic.hidden_input_grad);
  const double actor_step = actor.forward + 2 * (critic.forward + critic.hidden_input_grad + action_columns) +
                            actor.weight_grad + actor.hidden_input_grad;
  return targets + critics + actor_step;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// One learner's bench: `Learner` is learner::Td3 or learner::Sac, made from its options by make_options.
template <typename Learner, typename Options>
int RunUpdateBench(const char* name, const char* label, int argc, char** argv,
                   Options (*make_options)(int obs, int act)) {
  nn::TuneMallocForTraining();
  int64_t obs = 17, act = 6, threads = 1, reps = 5, batch = 256;
  double seconds = 2.0;
  bool json = false;
  const std::string command = std::string("lcerl-bench ") + name;
  ArgParser parser(command, std::string(label) + " update throughput (twin critics 256-256, batch 256) on random data.");
  parser.AddInt("obs", &obs, "observation size");
  parser.AddInt("act", &act, "action size");
  parser.AddInt("threads", &threads, "learner threads, 1 or 2");
  parser.AddInt("reps", &reps, "repetitions; the median is reported");
  parser.AddDouble("seconds", &seconds, "length of one repetition");
  parser.AddInt("batch", &batch, "batch size");
  parser.AddBool("json", &json, "one JSON object on stdout");
  if (auto exit_code = ParseCommandLine(parser, command, argc, argv)) return *exit_code;
  if (obs <= 0 || act <= 0 || reps <= 0 || batch <= 0 || seconds <= 0 || threads < 1 || threads > 2) {
    return UsageError(command, Status::InvalidArgument("sizes, reps, seconds must be positive; threads 1 or 2"));
  }

  Options options = make_options(static_cast<int>(obs), static_cast<int>(act));
  options.threads = static_cast<int>(threads);
  options.batch_size = static_cast<int>(batch);
  Learner learner(options);
  learner::ReplayBuffer buffer(20000, static_cast<int>(obs), static_cast<int>(act));
  Rng rng = Rng::Stream(1, "bench-data");
  std::vector<float> o(obs), a(act), o2(obs);
  for (int i = 0; i < 20000; ++i) {
    for (float& x : o) x = static_cast<float>(rng.Normal());
    for (float& x : a) x = static_cast<float>(rng.Uniform(-1, 1));
    for (float& x : o2) x = static_cast<float>(rng.Normal());
    buffer.Add(o.data(), a.data(), static_cast<float>(rng.Normal()), o2.data(), rng.Uniform01() < 0.01);
  }
  for (int i = 0; i < 50; ++i) learner.Update(buffer);  // warm-up: page in workspaces, settle the heap

  std::vector<double> rates;
  for (int64_t r = 0; r < reps; ++r) {
    const Clock::time_point start = Clock::now();
    int64_t updates = 0;
    double elapsed = 0;
    // Even counts keep TD3's half-rate actor step balanced within a repetition.
    do {
      learner.Update(buffer);
      learner.Update(buffer);
      updates += 2;
      elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    } while (elapsed < seconds);
    rates.push_back(updates / elapsed);
  }
  const double updates_per_s = Median(rates);
  const double flops = FlopsPerUpdate(learner);

  // Single-sample inference of the online actor (what a rollout step costs).
  const int calls = 20000;
  Rng noise = Rng::Stream(1, "bench-noise");
  auto act_once = [&] {
    if constexpr (std::is_same_v<Learner, learner::Sac>) learner.SampleAction(o.data(), noise, a.data());
    else learner.Act(o.data(), a.data());
  };
  for (int i = 0; i < 1000; ++i) act_once();
  const Clock::time_point start = Clock::now();
  for (int i = 0; i < calls; ++i) {
    o[i % obs] += 1e-3f;  // keep the compiler from hoisting the call
    act_once();
  }
  const double inference_us = 1e6 * std::chrono::duration<double>(Clock::now() - start).count() / calls;

  if (json) {
    std::printf("{\"algorithm\": \"%s\", \"obs\": %lld, \"act\": %lld, \"threads\": %lld, \"updates_per_s\": %.9g, "
                "\"gflops\": %.9g, \"mflop_per_update\": %.9g, \"reps\": %lld, \"actor_inference_us\": %.9g}\n",
                label, static_cast<long long>(obs), static_cast<long long>(act), static_cast<long long>(threads),
                updates_per_s, flops * updates_per_s / 1e9, flops / 1e6, static_cast<long long>(reps), inference_us);
  } else {
    std::printf("%s obs %lld act %lld threads %lld: %.1f updates/s (median of %lld; min %.1f max %.1f), %.1f GFLOP/s "
                "(%.0f MFLOP/update), actor inference %.2f us\n",
                label, static_cast<long long>(obs), static_cast<long long>(act), static_cast<long long>(threads),
                updates_per_s, static_cast<long long>(reps), *std::min_element(rates.begin(), rates.end()),
                *std::max_element(rates.begin(), rates.end()), flops * updates_per_s / 1e9, flops / 1e6, inference_us);
  }
  return 0;
}

learner::Td3Options Td3BenchOptions(int obs, int act) { return learner::Td3Options::Td3(obs, act, 1.0f, 1); }

learner::SacOptions SacBenchOptions(int obs, int act) {
  learner::SacOptions o;
  o.obs_dim = obs;
  o.act_dim = act;
  o.seed = 1;
  return o;
}

}  // namespace

int RunTd3Bench(int argc, char** argv) {
  return RunUpdateBench<learner::Td3>("td3", "TD3", argc, argv, &Td3BenchOptions);
}

int RunSacBench(int argc, char** argv) {
  return RunUpdateBench<learner::Sac>("sac", "SAC", argc, argv, &SacBenchOptions);
}

}  // namespace lcerl::bench
