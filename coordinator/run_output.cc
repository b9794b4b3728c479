#include "coordinator/run_output.h"

#include <spdlog/spdlog.h>

#include "common/nn/actor_file.h"
#include "common/util/text.h"
#include "coordinator/output_choice.h"

namespace lcerl::coordinator {

Status RunGenerations(const config::RunConfig& config, const std::string& out_dir, DriverPorts* ports,
                      const Driver& driver, const std::function<Status()>& generation, io::OutputRecord* output) {
  while (!ports->TrainingDone()) {
    if (Status s = ports->BetweenEpisodes(driver); !s.ok()) return s;
    if (Status s = generation(); !s.ok()) return s;
  }
  if (Status s = ports->EndTraining(); !s.ok()) return s;
  const DriverActor& champion = driver.best_archive();
  return WriteRunOutput(config, out_dir, ports, champion.id >= 0 ? &champion : nullptr, champion, driver.generation(),
                        output);
}

Status ReportGeneration(DriverPorts* ports, std::chrono::steady_clock::time_point start, io::GenerationRecord* record) {
  const StepCounts end = ports->Counts();
  record->counted_steps_end = end.counted_steps;
  record->total_env_steps_end = end.total_env_steps;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return ports->GenerationDone(*record, seconds);
}

StatusOr<bool> EpisodesWhole(const std::vector<EliteEpisode>& episodes, size_t expected, const DriverPorts& ports,
                             int64_t generation) {
  if (episodes.size() == expected && (episodes.empty() || episodes.back().whole)) return true;
  if (ports.TrainingDone()) return false;
  return Status::Internal("generation " + std::to_string(generation) + ": " + std::to_string(episodes.size()) + " of " +
                          std::to_string(expected) + " episodes came back, and the budget is not reached");
}

Status WriteRunOutput(const config::RunConfig& config, const std::string& out_dir, DriverPorts* ports,
                      const DriverActor* best_elite, const DriverActor& best_archive, int64_t generations,
                      io::OutputRecord* output) {
  OutputMeasurement measured;
  if (Status s = ports->MeasureOutput(best_elite, &measured); !s.ok()) return s;
  const OutputActor choice = ChooseOutput(measured.rl.mean, best_elite != nullptr, measured.best_elite.mean);
  const nn::MlpShape& shape = ports->ActorShape();
  const std::vector<float>& chosen = choice == OutputActor::kBestElite ? best_elite->params : measured.rl_params;
  if (Status s = nn::SaveActor(out_dir + "/final_actor.pb", shape, chosen.data()); !s.ok()) return s;
  if (best_archive.id >= 0)
    if (Status s = nn::SaveActor(out_dir + "/best_archive_actor.pb", shape, best_archive.params.data()); !s.ok())
      return s;
  const StepCounts counts = ports->Counts();
  const RunTotals totals = ports->Totals();
  io::OutputRecord& out = *output;
  out = io::OutputRecord();
  out.output = OutputActorName(choice);
  out.rl_return_mean = measured.rl.mean;
  out.rl_return_std = measured.rl.std;
  out.has_best_elite = best_elite != nullptr;
  if (best_elite != nullptr) {
    out.best_elite_id = best_elite->id;
    out.best_elite_return_mean = measured.best_elite.mean;
    out.best_elite_return_std = measured.best_elite.std;
  }
  out.counted_steps = counts.counted_steps;
  out.total_env_steps = counts.total_env_steps;
  out.generations = generations;
  out.counting = config::StepCounting_Name(config.budget().counting());
  out.wall_seconds = totals.wall_seconds;
  out.updates = totals.updates;
  out.update_seconds = totals.update_seconds;
  if (Status s = WriteTextFileAtomically(out_dir + "/output.json", io::OutputJson(out)); !s.ok()) return s;
  spdlog::info("{} {} seed {}: done in {}, {} generations, {} counted / {} total env steps, output {} "
               "(rl {:.1f}, best elite {:.1f})",
               config::Algorithm_Name(config.algorithm()), config.task().name(), config.seed(),
               FormatDuration(totals.wall_seconds), generations, counts.counted_steps, counts.total_env_steps,
               out.output, measured.rl.mean, measured.best_elite.mean);
  return Status::OK();
}

}  // namespace lcerl::coordinator
