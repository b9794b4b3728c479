#include "common/dds/validate.h"

#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>

#include "common/dds/vocabulary.h"
#include "common/nn/mlp_shape.h"

namespace lcerl::dds {
namespace {

template <typename T>
bool AllFinite(const std::vector<T>& v) {
  for (const T& x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

// Text fields hold no NUL byte: Fast CDR writes a string only up to its first NUL, so a sample carrying one would
// be another sample once forwarded, and a run id "run-x\0..." would read as "run-x" in every log line.
Status NoNulBytes(const char* type, std::initializer_list<std::pair<const char*, const std::string&>> fields) {
  for (const auto& [name, text] : fields)
    if (text.find('\0') != std::string::npos)
      return Status::InvalidArgument(std::string(type) + "." + name + " holds a NUL byte");
  return Status::OK();
}

Status SizeMismatch(const char* type, const char* field, uint64_t got, uint64_t want, const std::string& why) {
  return Status::InvalidArgument(std::string(type) + "." + field + " has " + std::to_string(got) +
                                 " elements, expected " + std::to_string(want) + " (" + why + ")");
}

}  // namespace

uint64_t ParameterCount(const std::vector<uint32_t>& layer_sizes) {
  uint64_t n = 0;
  for (size_t i = 0; i + 1 < layer_sizes.size(); ++i)
    n += uint64_t{layer_sizes[i]} * layer_sizes[i + 1] + layer_sizes[i + 1];
  return n;
}

// The actor fields shared by ActorWeights, Task (actor_*) and TaskResult (actor_*).
Status ValidateActor(const std::string& where, const std::vector<uint32_t>& sizes, const std::vector<float>& params,
                     float max_action, const std::string& origin) {
  if (sizes.size() < 2) return Status::InvalidArgument(where + "layer_sizes needs at least 2 entries");
  // nn::MlpShape's limits, which also keep ParameterCount far from wrapping around.
  if (sizes.size() > nn::kMaxMlpLayers + 1)
    return Status::InvalidArgument(where + "layer_sizes has " + std::to_string(sizes.size()) + " entries, at most " +
                                   std::to_string(nn::kMaxMlpLayers + 1));
  for (uint32_t s : sizes) {
    if (s == 0) return Status::InvalidArgument(where + "layer_sizes has a zero entry");
    if (s > static_cast<uint32_t>(nn::kMaxMlpWidth))
      return Status::InvalidArgument(where + "layer_sizes has an entry of " + std::to_string(s) + ", above " +
                                     std::to_string(nn::kMaxMlpWidth));
  }
  const uint64_t want = ParameterCount(sizes);
  if (params.size() != want)
    return Status::InvalidArgument(where + "parameters has " + std::to_string(params.size()) +
                                   " elements, expected " + std::to_string(want) + " (from layer_sizes)");
  if (!AllFinite(params)) return Status::InvalidArgument(where + "parameters has NaN or Inf");
  if (!(std::isfinite(max_action) && max_action > 0))
    return Status::InvalidArgument(where + "max_action must be finite and > 0");
  if (!IsOneOf(origin, origin::kAll)) return Status::InvalidArgument(where + "origin '" + origin + "' is unknown");
  return Status::OK();
}

Status Validate(const msg::ActorWeights& m) {
  if (Status s = NoNulBytes("ActorWeights", {{"run_id", m.run_id()}}); !s.ok()) return s;
  return ValidateActor("ActorWeights.", m.layer_sizes(), m.parameters(), m.max_action(), m.origin());
}

Status Validate(const msg::TransitionBatch& m) {
  if (Status s = NoNulBytes("TransitionBatch", {{"run_id", m.run_id()}, {"worker_id", m.worker_id()}}); !s.ok())
    return s;
  if (m.obs_dim() == 0 || m.act_dim() == 0) return Status::InvalidArgument("TransitionBatch obs_dim/act_dim is 0");
  const uint64_t n = m.count();
  const std::string dims = "count " + std::to_string(n) + " x obs_dim " + std::to_string(m.obs_dim());
  if (m.obs().size() != n * m.obs_dim()) return SizeMismatch("TransitionBatch", "obs", m.obs().size(), n * m.obs_dim(), dims);
  if (m.next_obs().size() != n * m.obs_dim())
    return SizeMismatch("TransitionBatch", "next_obs", m.next_obs().size(), n * m.obs_dim(), dims);
  if (m.actions().size() != n * m.act_dim())
    return SizeMismatch("TransitionBatch", "actions", m.actions().size(), n * m.act_dim(),
                        "count x act_dim " + std::to_string(m.act_dim()));
  if (m.rewards().size() != n) return SizeMismatch("TransitionBatch", "rewards", m.rewards().size(), n, "count");
  if (m.terminated().size() != n)
    return SizeMismatch("TransitionBatch", "terminated", m.terminated().size(), n, "count");
  if (m.truncated().size() != n) return SizeMismatch("TransitionBatch", "truncated", m.truncated().size(), n, "count");
  if (!AllFinite(m.obs()) || !AllFinite(m.next_obs()) || !AllFinite(m.actions()) || !AllFinite(m.rewards()))
    return Status::InvalidArgument("TransitionBatch has NaN or Inf in obs, next_obs, actions or rewards");
  return Status::OK();
}

Status Validate(const msg::Task& m) {
  if (Status s = NoNulBytes("Task", {{"run_id", m.run_id()}, {"worker_id", m.worker_id()}}); !s.ok()) return s;
  if (!IsOneOf(m.kind(), task_kind::kAll)) return Status::InvalidArgument("Task.kind '" + m.kind() + "' is unknown");
  if (m.episodes() == 0 && m.kind() != task_kind::kMutate) return Status::InvalidArgument("Task.episodes is 0");
  if (m.kind() == task_kind::kMutate && !IsOneOf(m.mutation(), mutation::kAll))
    return Status::InvalidArgument("Task.mutation '" + m.mutation() + "' is unknown");
  if (Status s = ValidateActor("Task.actor_", m.actor_layer_sizes(), m.actor_parameters(), m.actor_max_action(),
                               m.actor_origin());
      !s.ok())
    return s;
  const uint64_t obs_dim = m.actor_layer_sizes().front();
  if (m.states().size() != uint64_t{m.state_count()} * obs_dim)
    return SizeMismatch("Task", "states", m.states().size(), uint64_t{m.state_count()} * obs_dim,
                        "state_count x actor input size");
  if (!AllFinite(m.states())) return Status::InvalidArgument("Task.states has NaN or Inf");
  if (!std::isfinite(m.sigma()) || m.sigma() < 0) return Status::InvalidArgument("Task.sigma must be finite, >= 0");
  return Status::OK();
}

Status Validate(const msg::TaskResult& m) {
  if (Status s = NoNulBytes("TaskResult", {{"run_id", m.run_id()},
                                           {"worker_id", m.worker_id()},
                                           {"error", m.error()},
                                           {"mutation_winner", m.mutation_winner()}});
      !s.ok())
    return s;
  if (!m.ok()) return Status::OK();  // a failure report carries only the error
  if (!std::isfinite(m.fitness())) return Status::InvalidArgument("TaskResult.fitness is NaN or Inf");
  const uint64_t rounds = m.round_sigma().size();
  if (m.round_alpha().size() != rounds || m.round_f_plus().size() != rounds || m.round_f_minus().size() != rounds)
    return Status::InvalidArgument("TaskResult.round_* arrays differ in length");
  if (!m.actor_parameters().empty())
    return ValidateActor("TaskResult.actor_", m.actor_layer_sizes(), m.actor_parameters(), m.actor_max_action(),
                         m.actor_origin());
  return Status::OK();
}

Status Validate(const msg::StateSampleRequest& m) {
  if (Status s = NoNulBytes("StateSampleRequest", {{"run_id", m.run_id()}, {"stream", m.stream()}}); !s.ok())
    return s;
  if (!IsOneOf(m.source(), state_source::kAll))
    return Status::InvalidArgument("StateSampleRequest.source '" + m.source() + "' is unknown");
  if (m.count() == 0) return Status::InvalidArgument("StateSampleRequest.count is 0");
  if (m.stream().empty()) return Status::InvalidArgument("StateSampleRequest.stream is empty");
  return Status::OK();
}

Status Validate(const msg::StateSampleReply& m) {
  if (Status s = NoNulBytes("StateSampleReply", {{"run_id", m.run_id()}}); !s.ok()) return s;
  const uint64_t want = uint64_t{m.count()} * m.obs_dim();
  if (m.states().size() != want) return SizeMismatch("StateSampleReply", "states", m.states().size(), want, "count x obs_dim");
  if (!AllFinite(m.states())) return Status::InvalidArgument("StateSampleReply.states has NaN or Inf");
  return Status::OK();
}

Status Validate(const msg::SgdChildRequest& m) { return NoNulBytes("SgdChildRequest", {{"run_id", m.run_id()}}); }

Status Validate(const msg::LearnerCommand& m) {
  if (Status s = NoNulBytes("LearnerCommand", {{"run_id", m.run_id()}}); !s.ok()) return s;
  if (!IsOneOf(m.kind(), learner_command::kAll))
    return Status::InvalidArgument("LearnerCommand.kind '" + m.kind() + "' is unknown");
  return Status::OK();
}

Status Validate(const msg::LearnerReport& m) {
  if (Status s = NoNulBytes("LearnerReport", {{"run_id", m.run_id()}, {"error", m.error()}}); !s.ok()) return s;
  const uint64_t n = m.eval_steps().size();
  if (m.eval_return_mean().size() != n)
    return SizeMismatch("LearnerReport", "eval_return_mean", m.eval_return_mean().size(), n, "eval_steps");
  if (m.eval_return_std().size() != n)
    return SizeMismatch("LearnerReport", "eval_return_std", m.eval_return_std().size(), n, "eval_steps");
  if (m.eval_counted_steps().size() != n)
    return SizeMismatch("LearnerReport", "eval_counted_steps", m.eval_counted_steps().size(), n, "eval_steps");
  if (m.completed_task_steps().size() != m.completed_task_ids().size())
    return SizeMismatch("LearnerReport", "completed_task_steps", m.completed_task_steps().size(),
                        m.completed_task_ids().size(), "completed_task_ids");
  return Status::OK();
}
Status Validate(const msg::RunControl& m) {
  if (Status s = NoNulBytes("RunControl", {{"run_id", m.run_id()}, {"issuer", m.issuer()}}); !s.ok()) return s;
  if (!IsOneOf(m.command(), control::kAll))
    return Status::InvalidArgument("RunControl.command '" + m.command() + "' is unknown");
  return Status::OK();
}
Status Validate(const msg::LearnerStatus& m) {
  return NoNulBytes("LearnerStatus", {{"run_id", m.run_id()}, {"process_id", m.process_id()}});
}
Status Validate(const msg::WorkerStatus& m) {
  return NoNulBytes("WorkerStatus", {{"run_id", m.run_id()}, {"worker_id", m.worker_id()}, {"host", m.host()}});
}
Status Validate(const msg::CoordinatorStatus& m) {
  return NoNulBytes("CoordinatorStatus",
                    {{"run_id", m.run_id()}, {"process_id", m.process_id()}, {"phase", m.phase()}});
}

}  // namespace lcerl::dds
