#include "coordinator/answer_checks.h"

#include <algorithm>
#include <numeric>

#include "common/dds/vocabulary.h"
#include "common/env/memg/memg_spec.h"

namespace lcerl::coordinator {
namespace {

std::string Steps(uint64_t n) { return std::to_string(n); }

// What every report must satisfy: j never behind the learner's last report (but for RESTORE: a fresh learner's j
// is the checkpoint's), and within the budget. Only a batch of fitness steps (budget.counting EVERY_STEP) can pass
// the budget; once past it, j stays.
std::string CountedMismatch(uint64_t counted, uint64_t counted_before, const AnswerLimits& limits, bool restore,
                            bool may_pass_budget) {
  if (!restore && counted < counted_before)
    return "j = " + Steps(counted) + " is behind the learner's last report (" + Steps(counted_before) + ")";
  const uint64_t ceiling = restore ? limits.budget_steps : std::max(limits.budget_steps, counted_before);
  if (!may_pass_budget && counted > ceiling)
    return "j = " + Steps(counted) + " is past the budget of " + Steps(limits.budget_steps);
  return "";
}

}  // namespace

AnswerLimits AnswerLimitsOf(const config::RunConfig& config) {
  AnswerLimits limits;
  limits.budget_steps = static_cast<uint64_t>(config.budget().counted_steps());
  limits.max_episode_steps = config.task().name() == env::memg::kMemgTaskName
                                 ? static_cast<uint64_t>(env::memg::kHoursPerDay)
                                 : static_cast<uint64_t>(config.task().max_episode_steps());
  return limits;
}

std::string ReportMismatch(const msg::LearnerCommand& asked, const msg::LearnerReport& report,
                           uint64_t counted_before, const AnswerLimits& limits) {
  namespace kind = dds::learner_command;
  if (report.command_id() != asked.command_id())
    return "answers command " + std::to_string(report.command_id()) + ", not " + std::to_string(asked.command_id());
  const bool restore = asked.kind() == kind::kRestore;
  const bool fitness_steps = asked.kind() == kind::kFitnessSteps;
  if (std::string why = CountedMismatch(report.counted_steps(), counted_before, limits, restore, fitness_steps);
      !why.empty())
    return why;
  if (restore) return "";
  const uint64_t added = report.counted_steps() - counted_before;
  const std::string what = asked.kind() + " command " + std::to_string(asked.command_id());
  if (asked.kind() == kind::kRlEpisode && added > limits.max_episode_steps)
    return what + " added " + Steps(added) + " steps; one episode has at most " + Steps(limits.max_episode_steps);
  if (asked.kind() == kind::kElites) {
    const size_t elites = asked.elite_task_ids().size();
    if (report.elite_steps().size() > elites)
      return what + " reports " + std::to_string(report.elite_steps().size()) + " elites applied of " +
             std::to_string(elites);
    if (added > elites * limits.max_episode_steps)
      return what + " added " + Steps(added) + " steps; " + std::to_string(elites) + " episodes have at most " +
             Steps(elites * limits.max_episode_steps);
    for (uint64_t steps : report.elite_steps())
      if (steps > limits.max_episode_steps)
        return what + " applied " + Steps(steps) + " steps of one elite; an episode has at most " +
               Steps(limits.max_episode_steps);
  }
  if (fitness_steps) {
    const uint64_t fitness =
        std::accumulate(asked.fitness_steps().begin(), asked.fitness_steps().end(), uint64_t{0});
    if (added > fitness) return what + " added " + Steps(added) + " steps of " + Steps(fitness) + " fitness steps";
  }
  return "";
}

std::string ProgressMismatch(const msg::LearnerReport& progress, uint64_t counted_before, const AnswerLimits& limits) {
  return CountedMismatch(progress.counted_steps(), counted_before, limits, /*restore=*/false,
                         /*may_pass_budget=*/false);
}

std::string ReplyMismatch(const msg::StateSampleRequest& asked, uint32_t obs_dim, const msg::StateSampleReply& reply) {
  if (reply.request_id() != asked.request_id())
    return "answers request " + std::to_string(reply.request_id()) + ", not " + std::to_string(asked.request_id());
  if (reply.count() > asked.count())
    return std::to_string(reply.count()) + " states for a request of " + std::to_string(asked.count());
  if (obs_dim != 0 && reply.obs_dim() != obs_dim)
    return "states of width " + std::to_string(reply.obs_dim()) + "; the actors take " + std::to_string(obs_dim);
  if (reply.states().size() != static_cast<size_t>(reply.count()) * reply.obs_dim())
    return std::to_string(reply.states().size()) + " numbers for " + std::to_string(reply.count()) + " x " +
           std::to_string(reply.obs_dim()) + " states";
  return "";
}

std::string SgdChildMismatch(const msg::SgdChildRequest& asked, const std::vector<uint32_t>& layer_sizes,
                             const msg::ActorWeights& child) {
  if (child.request_id() != asked.request_id())
    return "answers request " + std::to_string(child.request_id()) + ", not " + std::to_string(asked.request_id());
  if (child.actor_id() != asked.child_actor_id())
    return "child " + std::to_string(child.actor_id()) + ", asked for " + std::to_string(asked.child_actor_id());
  if (!layer_sizes.empty() && child.layer_sizes() != layer_sizes) return "a child of another shape than the RL actor";
  return "";
}

}  // namespace lcerl::coordinator
