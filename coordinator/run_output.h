// The end of a population-based run (Algorithm 1 lines 37-38, and ERL's the same way): the better of the RL actor
// and the best elite by fresh measurements (output_choice.h), written as final_actor.pb, best_archive_actor.pb
// (the curve's second actor, when there is one) and output.json, last and whole: its presence marks a finished run
// (lcerl sweep). Shared by every driver, so that every algorithm's output files mean the same.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/config/lcerl_config.pb.h"
#include "common/io/run_records.h"
#include "common/util/status.h"
#include "coordinator/driver_ports.h"

namespace lcerl::coordinator {

// The run of a driver whose candidate output is its last generation's champion (driver.best_archive(): ERL,
// CEM-RL): generation() until the budget, the ports' BetweenEpisodes at the top of each, then EndTraining and
// WriteRunOutput.
Status RunGenerations(const config::RunConfig& config, const std::string& out_dir, DriverPorts* ports,
                      const Driver& driver, const std::function<Status()>& generation, io::OutputRecord* output);

// A generation's record completed and reported (GenerationDone): its end counts are the ports' now, its wall
// time the time since start.
Status ReportGeneration(DriverPorts* ports, std::chrono::steady_clock::time_point start, io::GenerationRecord* record);

// Whether a generation's `expected` evaluation episodes all came back whole: false when the budget cut them (the
// generation then ends without a selection); Internal, naming the generation, when some are missing though the
// budget is not reached.
StatusOr<bool> EpisodesWhole(const std::vector<EliteEpisode>& episodes, size_t expected, const DriverPorts& ports,
                             int64_t generation);

// best_elite: null when no generation ran (the RL actor is then the output); best_archive: id -1 when none.
// *output: what output.json says.
Status WriteRunOutput(const config::RunConfig& config, const std::string& out_dir, DriverPorts* ports,
                      const DriverActor* best_elite, const DriverActor& best_archive, int64_t generations,
                      io::OutputRecord* output);

}  // namespace lcerl::coordinator
