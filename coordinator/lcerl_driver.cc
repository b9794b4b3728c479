#include "coordinator/lcerl_driver.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "common/nn/actor_file.h"
#include "common/rng/lcerl_streams.h"
#include "common/util/text.h"
#include "coordinator/generation_selection.h"
#include "coordinator/driver_actor_state.h"
#include "coordinator/run_output.h"

namespace lcerl::coordinator {
namespace {

// The best of `actors` by BetterActor; nullptr if empty.
const DriverActor* BestOf(const std::vector<DriverActor>& actors) {
  const DriverActor* best = nullptr;
  for (const DriverActor& a : actors)
    if (best == nullptr || BetterActor(a.fitness, a.id, best->fitness, best->id)) best = &a;
  return best;
}

}  // namespace

LcerlDriver::LcerlDriver(const config::RunConfig& config, std::string out_dir, DriverPorts* ports)
    : config_(config),
      lcerl_(config.lcerl()),
      out_dir_(std::move(out_dir)),
      ports_(ports),
      gate_(LateStartGate::FromConfig(config)),
      archive_(std::make_unique<Archive>(config.lcerl().archive_size())) {}

Status LcerlDriver::Run() {
  while (!ports_->TrainingDone()) {
    if (Status s = ports_->BetweenEpisodes(*this); !s.ok()) return s;
    if (Status s = ports_->RlPhase(); !s.ok()) return s;
    if (ports_->TrainingDone()) break;
    // Line 10: the EA part runs after an RL episode once the gate is open.
    Status s = gate_.IsOpen(ports_->Counts().counted_steps) ? Generation() : ports_->AwaitRlProgress();
    if (!s.ok()) return s;
  }
  if (Status s = ports_->EndTraining(); !s.ok()) return s;
  return Finish();
}

Status LcerlDriver::RequireFinite(double value, const std::string& what) const {
  if (std::isfinite(value)) return Status::OK();
  return Status::Diverged("LCERL " + config_.task().name() + " seed " + std::to_string(config_.seed()) +
                          ", generation " + std::to_string(generation_) + ", counted step " +
                          std::to_string(ports_->Counts().counted_steps) + ": " + what + " is " +
                          NumberText(value) + "; the run stops before it reaches the archive and the clustering");
}

std::vector<DriverActor> LcerlDriver::EliteActors(const std::vector<int64_t>& ids,
                                                  const std::vector<DriverChild>& children) const {
  std::vector<DriverActor> elites;
  for (int64_t id : ids) {
    auto child = std::find_if(children.begin(), children.end(),
                              [id](const DriverChild& c) { return c.record.id == id; });
    if (child != children.end()) {
      elites.push_back({id, child->record.fitness, child->params});
    } else {
      const ArchiveEntry* entry = archive_->Find(id);  // SelectGeneration picks from the population or the archive
      elites.push_back({id, entry->fitness, entry->params});
    }
  }
  return elites;
}

Status LcerlDriver::Generation() {
  const uint64_t seed = config_.seed(), g = static_cast<uint64_t>(generation_);
  const int n = lcerl_.population_size();
  const StepCounts start = ports_->Counts();
  const auto wall_start = std::chrono::steady_clock::now();

  // Step 1: f_before of the current RL actor.
  DriverActor parent;
  if (Status s = ports_->RlActor(&parent); !s.ok()) return s;
  double f_before = 0;
  if (Status s = ports_->Fitness(g, parent.params, &f_before); !s.ok()) return s;
  if (Status s = RequireFinite(f_before, "the RL actor's fitness f_before"); !s.ok()) return s;

  // Step 2: the new population; even i proximal (DOPM or the ablation), odd i SGD (lines 11-18).
  std::vector<DriverChild> children(n);
  for (int i = 0; i < n; ++i) {
    children[i].record.id = static_cast<int64_t>(streams::ChildId(g, n, i));
    children[i].record.op = i % 2 == 1 ? "sgd" : lcerl_.mutation() == config::DOPM ? "dopm" : "proximal";
  }
  if (Status s = ports_->MakeChildren(g, parent.params, f_before, &children); !s.ok()) return s;
  for (const DriverChild& c : children)
    if (Status s = RequireFinite(c.record.fitness, "the fitness of child " + std::to_string(c.record.id)); !s.ok())
      return s;

  // Steps 3-4: archive insertion, clustering selection E_K, then E = E_K + the top of the population.
  std::vector<float> cluster_states;
  if (lcerl_.clustering())
    if (Status s = ports_->ClusterStates(g, &cluster_states); !s.ok()) return s;
  std::vector<PopulationMember> members;
  for (const DriverChild& c : children) members.push_back({c.record.id, c.record.fitness, &c.params});
  const GenerationSelection selection =
      SelectGeneration(lcerl_, ports_->ActorShape(), members, cluster_states, seed, g, archive_.get());

  // Step 5: the elites' episodes in E's order.
  last_elites_ = EliteActors(selection.elites, children);
  std::vector<EliteEpisode> episodes;
  std::vector<uint64_t> episode_streams;
  for (size_t e = 0; e < last_elites_.size(); ++e) episode_streams.push_back(streams::EliteTask(g, n, static_cast<int>(e)));
  if (Status s = ports_->RunElites(g, last_elites_, episode_streams, &episodes); !s.ok()) return s;
  for (size_t e = 0; e < episodes.size() && e < last_elites_.size(); ++e) {
    // lcerl.archive_reevaluation: a whole elite episode is one more evaluation of an archive entry.
    if (lcerl_.archive_reevaluation() && episodes[e].whole &&
        archive_->AddEvaluation(last_elites_[e].id, episodes[e].episode_return))
      last_elites_[e].fitness = archive_->Find(last_elites_[e].id)->fitness;
  }

  // The curve's best archive actor: the archive's best, or (no archive) the best of this E.
  if (lcerl_.clustering()) {
    const ArchiveEntry* best = archive_->Best();
    best_archive_ = {best->id, best->fitness, best->params};
  } else if (const DriverActor* best = BestOf(last_elites_); best != nullptr) {
    best_archive_ = *best;
  }
  if (best_archive_.id >= 0) ports_->BestArchiveChanged(best_archive_);

  io::GenerationRecord record;
  record.generation = generation_;
  record.counted_steps = start.counted_steps;
  record.total_env_steps = start.total_env_steps;
  record.f_before = f_before;
  for (DriverChild& c : children) record.children.push_back(std::move(c.record));
  for (const ArchiveEntry& e : archive_->entries()) record.archive.push_back({e.id, e.fitness});
  record.assignment = selection.assignment;
  record.evicted = selection.evicted;
  record.archive_elites = selection.archive_elites;
  record.elites = selection.elites;
  for (const EliteEpisode& e : episodes) {
    record.elite_returns.push_back(e.episode_return);
    record.elite_steps.push_back(e.steps);
  }
  ++generation_;
  return ReportGeneration(ports_, wall_start, &record);
}

Status LcerlDriver::Finish() {
  // Lines 37-38: the RL actor or the best-fitness actor of the last E, by fresh evaluations.
  return WriteRunOutput(config_, out_dir_, ports_, BestOf(last_elites_), best_archive_, generation_, &output_);
}

void LcerlDriver::SaveTo(LcerlDriverState* state) const {
  state->Clear();
  state->set_generation(generation_);
  for (const ArchiveEntry& e : archive_->entries()) {
    DriverActorState* entry = state->add_archive();
    ActorToState({e.id, e.fitness, e.params}, entry);
    entry->set_evaluations(e.evaluations);
  }
  if (best_archive_.id >= 0) {
    ActorToState(best_archive_, state->mutable_best_archive());
    state->mutable_best_archive()->set_evaluations(1);
  }
  for (const DriverActor& a : last_elites_) {
    DriverActorState* elite = state->add_last_elites();
    ActorToState(a, elite);
    elite->set_evaluations(1);
  }
}

Status LcerlDriver::CheckState(const LcerlDriverState& state, const config::LcerlConfig& lcerl, size_t actor_size) {
  // A checkpoint's CRC says its bytes are the ones written, not that they make sense: sizes, finiteness and
  // counts.
  auto check = [actor_size](const DriverActorState& a, const char* where) {
    return CheckActorState(a, actor_size, std::string(where) + " actor " + std::to_string(a.id()));
  };
  if (state.generation() < 0)
    return Status::Corruption("generation " + std::to_string(state.generation()) + " is negative");
  if (state.archive_size() > lcerl.archive_size())
    return Status::Corruption("archive of " + std::to_string(state.archive_size()) + " entries, capacity " +
                              std::to_string(lcerl.archive_size()));
  if (state.last_elites_size() > lcerl.population_size())
    return Status::Corruption(std::to_string(state.last_elites_size()) + " elites, more than the population of " +
                              std::to_string(lcerl.population_size()));
  for (const DriverActorState& a : state.archive())
    if (Status s = check(a, "archive"); !s.ok()) return s;
  if (state.has_best_archive())
    if (Status s = check(state.best_archive(), "best archive"); !s.ok()) return s;
  for (const DriverActorState& a : state.last_elites())
    if (Status s = check(a, "elite"); !s.ok()) return s;
  return Status::OK();
}

Status LcerlDriver::RestoreFrom(const LcerlDriverState& state, size_t actor_size) {
  if (Status s = CheckState(state, lcerl_, actor_size); !s.ok()) return s;
  auto archive = std::make_unique<Archive>(lcerl_.archive_size());
  for (const DriverActorState& a : state.archive()) {
    ArchiveEntry entry{a.id(), a.fitness(), {a.params().begin(), a.params().end()}};
    entry.evaluations = std::max(1, a.evaluations());
    archive->Insert(std::move(entry));  // within capacity: nothing evicted, order kept
  }
  DriverActor best_archive;
  if (state.has_best_archive()) best_archive = ActorOfState(state.best_archive());
  std::vector<DriverActor> last_elites;
  for (const DriverActorState& a : state.last_elites()) last_elites.push_back(ActorOfState(a));
  generation_ = state.generation();
  archive_ = std::move(archive);
  best_archive_ = std::move(best_archive);
  last_elites_ = std::move(last_elites);
  return Status::OK();
}

}  // namespace lcerl::coordinator
