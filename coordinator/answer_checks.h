// Answer checks: whether a sample that arrived under our run id can be the answer to what the coordinator asked.
// The run id keeps other runs out, not a process that writes under a live run's id (lcerl-topics demo-publish, a
// stale process, a bug); DDS Security closes that door. What stays open is refused here: a report for a command
// never sent or already answered, a step count the command cannot have produced, states or an SGD child of
// another shape. Each check returns why the answer does not fit, or an empty string when it does.
// Well-formedness (sizes that agree within a sample, finite numbers) is the readers' validator's
// (common/dds/validate.h); these compare a sample with its question.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/config/lcerl_config.pb.h"
#include "idl/lcerl.h"

namespace lcerl::coordinator {

struct AnswerLimits {
  uint64_t budget_steps = 0;       // budget.counted_steps: only fitness steps (EVERY_STEP) carry j past it
  uint64_t max_episode_steps = 0;  // the task's episode limit: one episode adds at most this many steps
};
// The limits of a run of this config (MEMG-v0's episode is a day whatever task.max_episode_steps says).
AnswerLimits AnswerLimitsOf(const config::RunConfig& config);

// A LearnerReport answering `asked`; counted_before is j as the learner last reported it (0 before any report).
std::string ReportMismatch(const msg::LearnerCommand& asked, const msg::LearnerReport& report,
                           uint64_t counted_before, const AnswerLimits& limits);
// An async progress report (command id 0) while RUN_ASYNC runs.
std::string ProgressMismatch(const msg::LearnerReport& progress, uint64_t counted_before, const AnswerLimits& limits);
// States for `asked`; obs_dim is the actors' input width (0: not known yet, not checked).
std::string ReplyMismatch(const msg::StateSampleRequest& asked, uint32_t obs_dim, const msg::StateSampleReply& reply);
// The SGD child for `asked`; layer_sizes are the RL actor's (empty: not known yet, not checked).
std::string SgdChildMismatch(const msg::SgdChildRequest& asked, const std::vector<uint32_t>& layer_sizes,
                             const msg::ActorWeights& child);

}  // namespace lcerl::coordinator
