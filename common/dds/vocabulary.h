// The string values of the topic types' enumerated fields (idl/lcerl.idl keeps its types flat; see there).
// Use these constants, never literals, when writing or comparing such fields.
#pragma once

#include <array>
#include <string_view>

namespace lcerl::dds {

namespace origin {
inline constexpr std::string_view kRl = "RL", kDopm = "DOPM", kProximal = "PROXIMAL", kSgd = "SGD",
                                  kCheckpoint = "CHECKPOINT", kSynthetic = "SYNTHETIC";
inline constexpr std::array kAll = {kRl, kDopm, kProximal, kSgd, kCheckpoint, kSynthetic};
}  // namespace origin

namespace task_kind {
inline constexpr std::string_view kEvaluate = "EVALUATE", kMutate = "MUTATE", kElite = "ELITE", kMeasure = "MEASURE";
inline constexpr std::array kAll = {kEvaluate, kMutate, kElite, kMeasure};
}  // namespace task_kind

namespace mutation {
inline constexpr std::string_view kDopm = "DOPM", kProximal = "PROXIMAL";
inline constexpr std::array kAll = {kDopm, kProximal};
}  // namespace mutation

namespace state_source {
inline constexpr std::string_view kReplay = "REPLAY", kPersonal = "PERSONAL";
inline constexpr std::array kAll = {kReplay, kPersonal};
}  // namespace state_source

namespace learner_command {
inline constexpr std::string_view kRlEpisode = "RL_EPISODE", kElites = "ELITES", kFinish = "FINISH",
                                  kRunAsync = "RUN_ASYNC", kCheckpoint = "CHECKPOINT", kRestore = "RESTORE",
                                  kFitnessSteps = "FITNESS_STEPS";
inline constexpr std::array kAll = {kRlEpisode, kElites, kFinish, kRunAsync, kCheckpoint, kRestore, kFitnessSteps};
}  // namespace learner_command

namespace control {
inline constexpr std::string_view kPause = "PAUSE", kResume = "RESUME", kStop = "STOP", kCheckpoint = "CHECKPOINT";
inline constexpr std::array kAll = {kPause, kResume, kStop, kCheckpoint};
}  // namespace control

template <size_t N>
bool IsOneOf(std::string_view value, const std::array<std::string_view, N>& allowed) {
  for (std::string_view a : allowed)
    if (a == value) return true;
  return false;
}

}  // namespace lcerl::dds
