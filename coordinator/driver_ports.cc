#include "coordinator/driver_ports.h"

namespace lcerl::coordinator {
namespace {

Status NotHere(const std::string& port) {
  return Status::Internal(port + " is CEM-RL's port, and these ports do not run CEM-RL");
}

}  // namespace

Status DriverPorts::RunStoredEpisodes(uint64_t, const std::vector<DriverActor>&, const std::vector<uint64_t>&,
                                      std::vector<EliteEpisode>*) {
  return NotHere("RunStoredEpisodes");
}

Status DriverPorts::TrainActors(uint64_t, int, int, const std::vector<uint64_t>&, std::vector<DriverActor>*) {
  return NotHere("TrainActors");
}

Status DriverPorts::SetRlActor(const std::vector<float>&) { return NotHere("SetRlActor"); }

}  // namespace lcerl::coordinator
