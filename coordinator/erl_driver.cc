#include "coordinator/erl_driver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <utility>

#include "common/config/config.h"
#include "common/nn/flat_params.h"
#include "common/nn/init.h"
#include "common/rng/lcerl_streams.h"
#include "common/util/text.h"
#include "coordinator/archive.h"
#include "coordinator/driver_actor_state.h"
#include "coordinator/run_output.h"

namespace lcerl::coordinator {

ErlOptions ErlOptionsFromConfig(const config::ErlConfig& erl) {
  ErlOptions o;
  o.population_size = erl.population_size();
  o.episodes_per_actor = erl.episodes_per_actor();
  o.sync_period = erl.sync_period();
  o.sync_spares_champion = erl.sync_spares_champion();
  o.epoch.elites = config::ErlElites(erl);
  o.epoch.tournament_size = erl.tournament_size();
  o.epoch.crossover_probability = erl.crossover_probability();
  o.epoch.mutation_probability = erl.mutation_probability();
  o.mutation.strength = erl.mutation_strength();
  o.mutation.fraction = erl.mutation_fraction();
  o.mutation.super_probability = erl.super_mutation_probability();
  o.mutation.super_strength = erl.super_mutation_strength();
  o.mutation.reset_probability = erl.reset_probability();
  o.mutation.weight_limit = erl.weight_limit();
  return o;
}

Status CheckErlOptions(const ErlOptions& options) {
  if (options.population_size < 2)
    return Status::InvalidArgument("ERL population_size must be >= 2, got " + std::to_string(options.population_size));
  if (options.episodes_per_actor < 1)
    return Status::InvalidArgument("ERL episodes_per_actor must be >= 1, got " +
                                   std::to_string(options.episodes_per_actor));
  if (options.sync_period < 1)
    return Status::InvalidArgument("ERL sync_period must be >= 1, got " + std::to_string(options.sync_period));
  return CheckErlEpochOptions(options.epoch, options.population_size);
}

ErlDriver::ErlDriver(const config::RunConfig& config, const ErlOptions& options, std::string out_dir,
                     DriverPorts* ports)
    : config_(config), options_(options), out_dir_(std::move(out_dir)), ports_(ports) {}

Status ErlDriver::RequireFinite(double value, const std::string& what) const {
  if (std::isfinite(value)) return Status::OK();
  return Status::Diverged(config::Algorithm_Name(config_.algorithm()) + " " + config_.task().name() + " seed " +
                          std::to_string(config_.seed()) + ", generation " + std::to_string(generation_) +
                          ", counted step " + std::to_string(ports_->Counts().counted_steps) + ": " + what + " is " +
                          NumberText(value) + "; the run stops before it reaches the selection");
}

Status ErlDriver::Run() {
  if (population_.empty()) {
    const nn::MlpShape& shape = ports_->ActorShape();
    const auto size = static_cast<size_t>(nn::ParamCount(shape));
    for (int i = 0; i < options_.population_size; ++i) {
      Rng rng = Rng::Stream(config_.seed(), streams::kErlPopulation, static_cast<uint64_t>(i));
      population_.emplace_back(size);
      nn::InitPyTorchDefault(shape, rng, population_.back().data());
      origins_.push_back("initial");
    }
  }
  return RunGenerations(config_, out_dir_, ports_, *this, [this] { return Generation(); }, &output_);
}

Status ErlDriver::Generation() {
  const uint64_t seed = config_.seed(), g = static_cast<uint64_t>(generation_);
  const int n = options_.population_size, k = options_.episodes_per_actor;
  const StepCounts start = ports_->Counts();
  const auto wall_start = std::chrono::steady_clock::now();
  auto id_of = [&](int slot) { return static_cast<int64_t>(streams::ChildId(g, n, slot)); };

  // 1. Every individual's episodes, stored and trained on.
  std::vector<DriverActor> episodes_of;
  std::vector<uint64_t> episode_streams;
  for (int slot = 0; slot < n; ++slot) {
    for (int e = 0; e < k; ++e) {
      episodes_of.push_back({id_of(slot), 0, population_[slot]});
      episode_streams.push_back(streams::ChildId(g, n * k, slot * k + e));
    }
  }
  std::vector<EliteEpisode> episodes;
  if (Status s = ports_->RunElites(g, episodes_of, episode_streams, &episodes); !s.ok()) return s;
  // The budget ended the generation (an individual's fitness would come from a cut episode): no selection.
  const StatusOr<bool> whole = EpisodesWhole(episodes, episodes_of.size(), *ports_, generation_);
  if (!whole.ok() || !*whole) return whole.status();
  std::vector<double> fitness(n, 0.0);
  for (int slot = 0; slot < n; ++slot) {
    for (int e = 0; e < k; ++e) fitness[slot] += episodes[slot * k + e].episode_return / k;
    if (Status s = RequireFinite(fitness[slot], "the fitness of individual " + std::to_string(slot)); !s.ok())
      return s;
  }

  // 2. The champion and the worst, before the epoch changes anything.
  // Ties to the lowest slot, both (their code's list.index of the max and of the min).
  int champion = 0, worst = 0;
  for (int slot = 1; slot < n; ++slot) {
    if (fitness[slot] > fitness[champion]) champion = slot;
    if (fitness[slot] < fitness[worst]) worst = slot;
  }
  champion_ = {id_of(champion), fitness[champion], population_[champion]};
  ports_->BestArchiveChanged(champion_);
  io::GenerationRecord record;
  record.generation = generation_;
  record.counted_steps = start.counted_steps;
  record.total_env_steps = start.total_env_steps;
  for (int slot = 0; slot < n; ++slot) {
    io::ChildRecord child;
    child.id = id_of(slot);
    child.op = origins_[slot];
    child.fitness = fitness[slot];
    record.children.push_back(std::move(child));
  }
  record.elites = {champion_.id};
  for (const EliteEpisode& e : episodes) {
    record.elite_returns.push_back(e.episode_return);
    record.elite_steps.push_back(e.steps);
  }

  // 3. The new population.
  Rng plan_rng = Rng::Stream(seed, streams::kErlEpoch, g);
  const ErlEpochPlan plan = PlanErlEpoch(fitness, options_.epoch, plan_rng);
  std::vector<std::string> origins(n, "kept");
  for (const auto& c : plan.elite_copies) origins[c.to] = "elite_copy";
  for (const auto& c : plan.crossovers) origins[c.a] = origins[c.b] = "crossover";
  for (const auto& [a, b] : plan.offspring_crossovers) origins[a] = origins[b] = "crossover";
  for (int slot : plan.mutated) origins[slot] += "+mutated";
  ApplyErlEpoch(plan, ports_->ActorShape(), options_.mutation,
                [&](uint64_t i) { return Rng::Stream(seed, streams::kErlCrossover, streams::ChildId(g, n, static_cast<int>(i))); },
                [&](uint64_t slot) { return Rng::Stream(seed, streams::kErlMutation, streams::ChildId(g, n, static_cast<int>(slot))); },
                &population_);

  // 4. The RL actor's episode.
  if (!ports_->TrainingDone())
    if (Status s = ports_->RlPhase(); !s.ok()) return s;

  // 5. The RL actor into the worst individual's slot.
  if ((g + 1) % static_cast<uint64_t>(options_.sync_period) == 0) {
    DriverActor rl;
    if (Status s = ports_->RlActor(&rl); !s.ok()) return s;
    int target = worst;
    if (options_.sync_spares_champion && target == plan.champion) target = (target + 1) % n;
    population_[target] = std::move(rl.params);
    origins[target] = "rl_sync";
  }
  origins_ = std::move(origins);

  ++generation_;
  return ReportGeneration(ports_, wall_start, &record);
}

void ErlDriver::SaveTo(ErlDriverState* state) const {
  state->Clear();
  state->set_generation(generation_);
  for (size_t slot = 0; slot < population_.size(); ++slot) {
    ActorToState({static_cast<int64_t>(slot), 0, population_[slot]}, state->add_population());
    state->add_origins(origins_[slot]);
  }
  if (champion_.id >= 0) ActorToState(champion_, state->mutable_champion());
}

Status ErlDriver::CheckState(const ErlDriverState& state, const ErlOptions& options, size_t actor_size) {
  if (state.generation() < 0) return Status::Corruption("ERL state: generation " + std::to_string(state.generation()));
  if (state.population_size() != options.population_size || state.origins_size() != options.population_size)
    return Status::Corruption("ERL state: " + std::to_string(state.population_size()) + " individuals and " +
                              std::to_string(state.origins_size()) + " origins, the run has " +
                              std::to_string(options.population_size));
  for (int slot = 0; slot < state.population_size(); ++slot)
    if (Status s = CheckActorState(state.population(slot), actor_size, "ERL individual " + std::to_string(slot));
        !s.ok())
      return s;
  if (state.has_champion())
    if (Status s = CheckActorState(state.champion(), actor_size, "ERL champion"); !s.ok()) return s;
  return Status::OK();
}

Status ErlDriver::RestoreFrom(const ErlDriverState& state, size_t actor_size) {
  if (Status s = CheckState(state, options_, actor_size); !s.ok()) return s;
  generation_ = state.generation();
  population_.clear();
  origins_.clear();
  for (int slot = 0; slot < state.population_size(); ++slot) {
    population_.emplace_back(state.population(slot).params().begin(), state.population(slot).params().end());
    origins_.push_back(state.origins(slot));
  }
  champion_ = state.has_champion() ? ActorOfState(state.champion()) : DriverActor();
  return Status::OK();
}

}  // namespace lcerl::coordinator
