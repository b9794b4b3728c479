// Synthetic samples of every topic type, a pure function of (run_id, index): `lcerl-topics demo-publish`
// publishes them so the monitor can be tried alone, and tests regenerate them to check what arrived.
// Arrays are filled from Rng::Stream(index, "demo/<type>"), so a checksum identifies the content.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "idl/lcerl.h"

namespace lcerl::dds {

// Walker2d-sized actor by default: 17 -> 256 -> 256 -> 6, 72,710 floats (about 290 KB).
msg::ActorWeights DemoActorWeights(const std::string& run_id, uint64_t index,
                                   std::vector<uint32_t> layer_sizes = {17, 256, 256, 6});
// `count` transitions of dims (obs_dim, act_dim); sequence_number = index; last one terminated if index is odd.
msg::TransitionBatch DemoTransitionBatch(const std::string& run_id, uint64_t index, uint32_t count = 64,
                                         uint32_t obs_dim = 17, uint32_t act_dim = 6);
msg::Task DemoTask(const std::string& run_id, uint64_t index);
msg::TaskResult DemoTaskResult(const std::string& run_id, uint64_t index);
msg::StateSampleRequest DemoStateSampleRequest(const std::string& run_id, uint64_t index);
msg::StateSampleReply DemoStateSampleReply(const std::string& run_id, uint64_t index);
msg::SgdChildRequest DemoSgdChildRequest(const std::string& run_id, uint64_t index);
msg::LearnerCommand DemoLearnerCommand(const std::string& run_id, uint64_t index);
msg::LearnerReport DemoLearnerReport(const std::string& run_id, uint64_t index);
msg::RunControl DemoRunControl(const std::string& run_id, uint64_t index);
msg::LearnerStatus DemoLearnerStatus(const std::string& run_id, uint64_t index);
msg::WorkerStatus DemoWorkerStatus(const std::string& run_id, uint64_t index);
msg::CoordinatorStatus DemoCoordinatorStatus(const std::string& run_id, uint64_t index);

// FNV-1a over the bytes of the values: equal content <=> equal checksum (for all practical purposes).
uint64_t Checksum(const std::vector<float>& values);
uint64_t Checksum(const std::vector<double>& values);

}  // namespace lcerl::dds
