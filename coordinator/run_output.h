// The end of a population-based run (Algorithm 1 lines 37-38, and ERL's the same way): the better of the RL actor
// and the best elite by fresh measurements (output_choice.h), written as final_actor.pb, best_archive_actor.pb
// (the curve's second actor, when there is one) and output.json, last and whole: its presence marks a finished run
// (lcerl sweep). Shared by every driver, so that every algorithm's output files mean the same.
#pragma once

#include <cstdint>
#include <string>

#include "common/config/lcerl_config.pb.h"
#include "common/io/run_records.h"
#include "common/util/status.h"
#include "coordinator/driver_ports.h"

namespace lcerl::coordinator {

// best_elite: null when no generation ran (the RL actor is then the output); best_archive: id -1 when none.
// *output: what output.json says.
Status WriteRunOutput(const config::RunConfig& config, const std::string& out_dir, DriverPorts* ports,
                      const DriverActor* best_elite, const DriverActor& best_archive, int64_t generations,
                      io::OutputRecord* output);

}  // namespace lcerl::coordinator
