#include "coordinator/cemrl_driver.h"

#include <chrono>
#include <cmath>
#include <utility>

#include "common/config/config.h"
#include "common/rng/lcerl_streams.h"
#include "common/util/text.h"
#include "coordinator/driver_actor_state.h"
#include "coordinator/run_output.h"

namespace lcerl::coordinator {

CemRlOptions CemRlOptionsFromConfig(const config::CemRlConfig& cemrl) {
  CemRlOptions o;
  o.cem.population = cemrl.population_size();
  o.cem.parents = cemrl.parents();
  o.cem.initial_variance = cemrl.initial_variance();
  o.cem.damping = cemrl.damping();
  o.cem.damping_limit = cemrl.damping_limit();
  o.cem.damping_decay = cemrl.damping_decay();
  o.cem.divide_variance_by_parents = cemrl.divide_variance_by_parents();
  o.trained_individuals = cemrl.trained_individuals();
  o.gradient_start_steps = cemrl.gradient_start_steps();
  return o;
}

Status CheckCemRlOptions(const CemRlOptions& options) {
  if (Status s = CheckCemOptions(options.cem); !s.ok()) return s;
  if (options.trained_individuals < 0 || options.trained_individuals > options.cem.population)
    return Status::InvalidArgument("CEM-RL trained_individuals must be in [0, " +
                                   std::to_string(options.cem.population) + "], got " +
                                   std::to_string(options.trained_individuals));
  if (options.gradient_start_steps < 0)
    return Status::InvalidArgument("CEM-RL gradient_start_steps must be >= 0, got " +
                                   std::to_string(options.gradient_start_steps));
  return Status::OK();
}

CemRlDriver::CemRlDriver(const config::RunConfig& config, const CemRlOptions& options, std::string out_dir,
                         DriverPorts* ports)
    : config_(config), options_(options), out_dir_(std::move(out_dir)), ports_(ports) {}

Status CemRlDriver::Run() {
  if (!cem_) {
    DriverActor initial;
    if (Status s = ports_->RlActor(&initial); !s.ok()) return s;
    cem_.emplace(initial.params, options_.cem);
  }
  return RunGenerations(config_, out_dir_, ports_, *this, [this] { return Generation(); }, &output_);
}

Status CemRlDriver::Generation() {
  const uint64_t seed = config_.seed(), g = static_cast<uint64_t>(generation_);
  const int n = options_.cem.population, trained = options_.trained_individuals;
  const StepCounts start = ports_->Counts();
  const auto wall_start = std::chrono::steady_clock::now();

  // 1. The samples.
  Rng ask_rng = Rng::Stream(seed, streams::kCemRlAsk, g);
  std::vector<std::vector<float>> samples = cem_->Ask(ask_rng);
  std::vector<DriverActor> actors(n);
  std::vector<uint64_t> actor_streams(n);
  for (int i = 0; i < n; ++i) {
    actor_streams[i] = streams::ChildId(g, n, i);
    actors[i] = {static_cast<int64_t>(actor_streams[i]), 0, std::move(samples[i])};
  }

  // 2. The gradient steps, on the first `trained` samples, once the warm-up of pure CEM is over.
  io::GenerationRecord record;
  const bool gradient = start.counted_steps > options_.gradient_start_steps && trained > 0 && last_generation_steps_ > 0;
  if (gradient) {
    std::vector<DriverActor> to_train(actors.begin(), actors.begin() + trained);
    const std::vector<uint64_t> train_streams(actor_streams.begin(), actor_streams.begin() + trained);
    const int critic_steps = static_cast<int>(last_generation_steps_ / trained);
    const int actor_steps = static_cast<int>(last_generation_steps_);
    if (Status s = ports_->TrainActors(g, critic_steps, actor_steps, train_streams, &to_train); !s.ok()) return s;
    for (int i = 0; i < trained; ++i) actors[i].params = std::move(to_train[i].params);
  }

  // 3. One episode of each.
  std::vector<EliteEpisode> episodes;
  if (Status s = ports_->RunStoredEpisodes(g, actors, actor_streams, &episodes); !s.ok()) return s;
  const StatusOr<bool> whole = EpisodesWhole(episodes, actors.size(), *ports_, generation_);
  if (!whole.ok() || !*whole) return whole.status();
  std::vector<double> fitness(n);
  int64_t steps = 0;
  for (int i = 0; i < n; ++i) {
    fitness[i] = episodes[i].episode_return;
    steps += episodes[i].steps;
    if (!std::isfinite(fitness[i]))
      return Status::Diverged("CEMRL " + config_.task().name() + " seed " + std::to_string(seed) + ", generation " +
                              std::to_string(generation_) + ", counted step " +
                              std::to_string(ports_->Counts().counted_steps) + ": the fitness of sample " +
                              std::to_string(i) + " is " + NumberText(fitness[i]) +
                              "; the run stops before the distribution is refitted");
  }

  // 4. The champion; the distribution refitted to the samples as evaluated.
  int champion = 0;
  for (int i = 1; i < n; ++i)
    if (fitness[i] > fitness[champion]) champion = i;
  champion_ = actors[champion];
  champion_.fitness = fitness[champion];
  ports_->BestArchiveChanged(champion_);
  record.generation = generation_;
  record.counted_steps = start.counted_steps;
  record.total_env_steps = start.total_env_steps;
  for (int i = 0; i < n; ++i) {
    io::ChildRecord child;
    child.id = actors[i].id;
    child.op = gradient && i < trained ? "cem+td3" : "cem";
    child.fitness = fitness[i];
    record.children.push_back(std::move(child));
    record.elite_returns.push_back(episodes[i].episode_return);
    record.elite_steps.push_back(episodes[i].steps);
  }
  record.elites = {champion_.id};
  std::vector<std::vector<float>> evaluated(n);
  for (int i = 0; i < n; ++i) evaluated[i] = std::move(actors[i].params);
  cem_->Tell(evaluated, fitness);
  last_generation_steps_ = steps;

  // 5. The mean, the policy CEM-RL reports.
  if (Status s = ports_->SetRlActor(cem_->MeanParams()); !s.ok()) return s;

  ++generation_;
  return ReportGeneration(ports_, wall_start, &record);
}

void CemRlDriver::SaveTo(CemRlDriverState* state) const {
  state->Clear();
  state->set_generation(generation_);
  if (cem_) {
    state->mutable_mean()->Assign(cem_->mean().begin(), cem_->mean().end());
    state->mutable_variance()->Assign(cem_->variance().begin(), cem_->variance().end());
    state->set_damping(cem_->damping());
  }
  state->set_last_generation_steps(last_generation_steps_);
  if (champion_.id >= 0) ActorToState(champion_, state->mutable_champion());
}

Status CemRlDriver::CheckState(const CemRlDriverState& state, size_t actor_size) {
  if (state.generation() < 0 || state.last_generation_steps() < 0)
    return Status::Corruption("CEM-RL state: generation " + std::to_string(state.generation()) + ", last steps " +
                              std::to_string(state.last_generation_steps()));
  if (state.mean_size() != static_cast<int>(actor_size) || state.variance_size() != static_cast<int>(actor_size))
    return Status::Corruption("CEM-RL state: " + std::to_string(state.mean_size()) + " means and " +
                              std::to_string(state.variance_size()) + " variances, the network has " +
                              std::to_string(actor_size) + " parameters");
  for (int i = 0; i < state.mean_size(); ++i) {
    if (!std::isfinite(state.mean(i)))
      return Status::Corruption("CEM-RL state: mean " + std::to_string(i) + " is " + NumberText(state.mean(i)));
    if (!(std::isfinite(state.variance(i)) && state.variance(i) > 0))
      return Status::Corruption("CEM-RL state: variance " + std::to_string(i) + " is " +
                                NumberText(state.variance(i)));
  }
  if (!(std::isfinite(state.damping()) && state.damping() > 0))
    return Status::Corruption("CEM-RL state: damping " + NumberText(state.damping()));
  if (state.has_champion()) return CheckActorState(state.champion(), actor_size, "CEM-RL champion");
  return Status::OK();
}

Status CemRlDriver::RestoreFrom(const CemRlDriverState& state, size_t actor_size) {
  if (Status s = CheckState(state, actor_size); !s.ok()) return s;
  SepCem cem(std::vector<float>(actor_size, 0.0f), options_.cem);
  if (Status s = cem.Restore(std::vector<double>(state.mean().begin(), state.mean().end()),
                             std::vector<double>(state.variance().begin(), state.variance().end()), state.damping());
      !s.ok())
    return Status::Corruption(s.message());
  cem_.emplace(std::move(cem));
  generation_ = state.generation();
  last_generation_steps_ = state.last_generation_steps();
  champion_ = state.has_champion() ? ActorOfState(state.champion()) : DriverActor();
  return Status::OK();
}

}  // namespace lcerl::coordinator
