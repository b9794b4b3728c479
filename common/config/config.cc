#include "common/config/config.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>
#include <utility>

#include "common/config/memg_config.h"
#include "common/env/registry.h"
#include "common/rng/rng.h"
#include "common/util/dds_address.h"
#include "common/util/text.h"

namespace lcerl::config {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

class CollectErrors : public google::protobuf::io::ErrorCollector {
 public:
  explicit CollectErrors(std::string source) : source_(std::move(source)) {}
  void AddError(int line, int column, const std::string& message) override {
    if (!first_.empty()) return;
    first_ = source_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
    line_ = static_cast<size_t>(line);
  }
  size_t line() const { return line_; }
  void AddWarning(int, int, const std::string&) override {}
  const std::string& first() const { return first_; }

 private:
  std::string source_;
  std::string first_;
  size_t line_ = 0;
};

Status SetScalarFromText(Message* msg, const FieldDescriptor* field, const std::string& text,
                         const std::string& path) {
  const Reflection* r = msg->GetReflection();
  auto bad = [&](const char* what) {
    return Status::InvalidArgument("--set " + path + "=" + text + ": " + what);
  };
  char* end = nullptr;
  errno = 0;
  switch (field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_STRING: {
      std::string v = text;
      if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
      r->SetString(msg, field, v);
      return Status::OK();
    }
    case FieldDescriptor::CPPTYPE_BOOL:
      if (text == "true" || text == "1") r->SetBool(msg, field, true);
      else if (text == "false" || text == "0") r->SetBool(msg, field, false);
      else return bad("expected true or false");
      return Status::OK();
    case FieldDescriptor::CPPTYPE_ENUM: {
      const auto* value = field->enum_type()->FindValueByName(text);
      if (value == nullptr) {
        std::string names;
        for (int i = 0; i < field->enum_type()->value_count(); ++i)
          names += (i ? "|" : "") + field->enum_type()->value(i)->name();
        return bad(("expected one of " + names).c_str());
      }
      r->SetEnum(msg, field, value);
      return Status::OK();
    }
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_FLOAT: {
      double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || errno != 0) return bad("not a number");
      if (field->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) r->SetDouble(msg, field, v);
      else r->SetFloat(msg, field, static_cast<float>(v));
      return Status::OK();
    }
    case FieldDescriptor::CPPTYPE_INT32:
    case FieldDescriptor::CPPTYPE_INT64: {
      long long v = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno != 0) return bad("not an integer");
      if (field->cpp_type() == FieldDescriptor::CPPTYPE_INT32) {
        if (v < INT32_MIN || v > INT32_MAX) return bad("out of 32-bit range");
        r->SetInt32(msg, field, static_cast<int32_t>(v));
      } else {
        r->SetInt64(msg, field, v);
      }
      return Status::OK();
    }
    case FieldDescriptor::CPPTYPE_UINT32:
    case FieldDescriptor::CPPTYPE_UINT64: {
      if (!text.empty() && text[0] == '-') return bad("must not be negative");
      unsigned long long v = std::strtoull(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno != 0) return bad("not a non-negative integer");
      if (field->cpp_type() == FieldDescriptor::CPPTYPE_UINT32) r->SetUInt32(msg, field, static_cast<uint32_t>(v));
      else r->SetUInt64(msg, field, v);
      return Status::OK();
    }
    case FieldDescriptor::CPPTYPE_MESSAGE:
      return bad("names a message, not a field; use a.b.c=VALUE down to a scalar");
  }
  return bad("unsupported field type");
}

void FillDefaultsOf(Message* msg) {
  const Reflection* r = msg->GetReflection();
  const auto* d = msg->GetDescriptor();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    if (f->is_repeated()) continue;
    if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      FillDefaultsOf(r->MutableMessage(msg, f));
      continue;
    }
    if (r->HasField(*msg, f) || !f->has_default_value()) continue;
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_STRING: r->SetString(msg, f, f->default_value_string()); break;
      case FieldDescriptor::CPPTYPE_BOOL: r->SetBool(msg, f, f->default_value_bool()); break;
      case FieldDescriptor::CPPTYPE_ENUM: r->SetEnum(msg, f, f->default_value_enum()); break;
      case FieldDescriptor::CPPTYPE_DOUBLE: r->SetDouble(msg, f, f->default_value_double()); break;
      case FieldDescriptor::CPPTYPE_FLOAT: r->SetFloat(msg, f, f->default_value_float()); break;
      case FieldDescriptor::CPPTYPE_INT32: r->SetInt32(msg, f, f->default_value_int32()); break;
      case FieldDescriptor::CPPTYPE_INT64: r->SetInt64(msg, f, f->default_value_int64()); break;
      case FieldDescriptor::CPPTYPE_UINT32: r->SetUInt32(msg, f, f->default_value_uint32()); break;
      case FieldDescriptor::CPPTYPE_UINT64: r->SetUInt64(msg, f, f->default_value_uint64()); break;
      case FieldDescriptor::CPPTYPE_MESSAGE: break;
    }
  }
}

// A field's value in a message: floating-point ones as NumberText (1.0000001 stays 1.0000001, not "1").
template <typename T>
std::string Text(T value) {
  if constexpr (std::is_floating_point_v<T>) return NumberText(value);
  else return std::to_string(value);
}

// The first floating-point field of msg (set or defaulted, nested messages included) that is NaN or infinite, as
// "a.b: got inf"; empty if none. No run can use such a value: an infinite learning rate or reward weight only
// makes the training diverge later, far from its cause.
std::string FirstNonFiniteField(const Message& msg, const std::string& prefix) {
  const Reflection* r = msg.GetReflection();
  const auto* d = msg.GetDescriptor();
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* f = d->field(i);
    const std::string path = prefix + f->name();
    if (f->is_repeated()) {
      for (int k = 0; k < r->FieldSize(msg, f); ++k) {
        double v = 0;
        if (f->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) v = r->GetRepeatedDouble(msg, f, k);
        else if (f->cpp_type() == FieldDescriptor::CPPTYPE_FLOAT) v = r->GetRepeatedFloat(msg, f, k);
        else if (f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
          const std::string inner =
              FirstNonFiniteField(r->GetRepeatedMessage(msg, f, k), path + "[" + std::to_string(k) + "].");
          if (!inner.empty()) return inner;
        }
        if (!std::isfinite(v)) return path + "[" + std::to_string(k) + "]: got " + Text(v);
      }
      continue;
    }
    double v = 0;
    switch (f->cpp_type()) {
      case FieldDescriptor::CPPTYPE_MESSAGE: {
        if (!r->HasField(msg, f)) continue;  // defaults only: those are finite
        const std::string inner = FirstNonFiniteField(r->GetMessage(msg, f), path + ".");
        if (!inner.empty()) return inner;
        continue;
      }
      case FieldDescriptor::CPPTYPE_DOUBLE: v = r->GetDouble(msg, f); break;
      case FieldDescriptor::CPPTYPE_FLOAT: v = r->GetFloat(msg, f); break;
      default: continue;
    }
    if (!std::isfinite(v)) return path + ": got " + Text(v);
  }
  return "";
}

// Collects the first violated rule as "<source>: <field>: <what>".
class Checker {
 public:
  explicit Checker(const std::string& source) : source_(source) {}
  void Require(bool ok, const std::string& field, const std::string& what) {
    if (!ok && first_.empty()) first_ = source_ + ": " + field + ": " + what;
  }
  template <typename T>
  void Positive(T value, const std::string& field) {
    Require(value > 0, field, "must be > 0, got " + Text(value));
  }
  template <typename T>
  void InRange(T value, T low, T high, const std::string& field) {
    Require(value >= low && value <= high && !std::isnan(static_cast<double>(value)), field,
            "must be in [" + Text(low) + ", " + Text(high) + "], got " + Text(value));
  }
  Status status() const { return first_.empty() ? Status::OK() : Status::InvalidArgument(first_); }

 private:
  std::string source_;
  std::string first_;
};

}  // namespace

Status ParseRunConfigText(const std::string& text, const std::string& source, RunConfig* config) {
  google::protobuf::TextFormat::Parser parser;
  CollectErrors errors(source);
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, config)) {
    if (errors.first().empty()) return Status::InvalidArgument(source + ": not a valid RunConfig");
    // Quote the offending line: the parser's message names the token, the line shows which field it was in.
    std::string line;
    const size_t line_no = errors.line();
    std::istringstream lines(text);
    for (size_t i = 0; i <= line_no && std::getline(lines, line); ++i) {
    }
    // Quoted printable and short: a binary file given as a config must not write its bytes to the terminal.
    if (line.size() > 120) line = line.substr(0, 120) + "...";
    for (char& ch : line)
      if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) ch = '?';
    return Status::InvalidArgument(errors.first() + " (in: " + line + ")");
  }
  return Status::OK();
}

Status ApplyOverride(const std::string& assignment, RunConfig* config) {
  size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    return Status::InvalidArgument("--set " + assignment + ": expected a.b.c=VALUE");
  const std::string path = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  Message* msg = config;
  size_t start = 0;
  while (true) {
    size_t dot = path.find('.', start);
    const std::string name = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    const FieldDescriptor* field = msg->GetDescriptor()->FindFieldByName(name);
    if (field == nullptr)
      return Status::InvalidArgument("--set " + assignment + ": " + msg->GetDescriptor()->full_name() +
                                     " has no field '" + name + "'");
    if (field->is_repeated())
      return Status::InvalidArgument("--set " + assignment + ": repeated fields cannot be set this way");
    if (dot == std::string::npos) return SetScalarFromText(msg, field, value, path);
    if (field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE)
      return Status::InvalidArgument("--set " + assignment + ": '" + name + "' is not a message");
    msg = msg->GetReflection()->MutableMessage(msg, field);
    start = dot + 1;
  }
}

Status ValidateRunConfig(const RunConfig& c, const std::string& source) {
  Checker check(source);
  if (const std::string field = FirstNonFiniteField(c, ""); !field.empty()) {
    const size_t colon = field.find(':');
    check.Require(false, field.substr(0, colon), "must be a finite number" + field.substr(colon));
  }
  const std::string& task = c.task().name();
  std::string known;
  for (const std::string& name : env::RegisteredTaskNames()) known += (known.empty() ? "" : ", ") + name;
  check.Require(env::IsRegisteredTask(task), "task.name", "unknown task '" + task + "' (known: " + known + ")");
  check.Positive(c.task().max_episode_steps(), "task.max_episode_steps");
  if (c.task().has_reset_noise_scale())
    check.Require(c.task().reset_noise_scale() >= 0, "task.reset_noise_scale", "must be >= 0");
  if (c.task().has_ctrl_cost_weight())
    check.Require(c.task().ctrl_cost_weight() >= 0, "task.ctrl_cost_weight", "must be >= 0");
  if (c.task().has_use_contact_forces() || c.task().has_contact_cost_weight())
    check.Require(task == "Ant-v4", "task.use_contact_forces", "only Ant-v4 has contact forces, task is " + task);
  if (task == env::memg::kMemgTaskName) {
    const Status memg = ValidateMemgTaskConfig(c.task());
    check.Require(memg.ok(), "task.memg", memg.message());
  }

  const Td3Config& t = c.td3();
  // Upper limits well past any network this CPU learner can train, so that a typo fails here and not as an
  // allocation failure later.
  check.InRange(t.hidden_width(), 1, kMaxHiddenWidth, "td3.hidden_width");
  check.InRange(t.hidden_layers(), 1, kMaxHiddenLayers, "td3.hidden_layers");
  check.InRange(t.batch_size(), 1, kMaxBatchSize, "td3.batch_size");
  check.Positive(t.actor_lr(), "td3.actor_lr");
  check.Positive(t.critic_lr(), "td3.critic_lr");
  check.InRange(t.gamma(), 0.0, 1.0, "td3.gamma");
  check.InRange(t.tau(), 0.0, 1.0, "td3.tau");
  check.Require(t.tau() > 0, "td3.tau", "must be > 0");
  check.Require(t.policy_noise() >= 0, "td3.policy_noise", "must be >= 0");
  check.Require(t.noise_clip() >= 0, "td3.noise_clip", "must be >= 0");
  check.Positive(t.policy_delay(), "td3.policy_delay");
  check.Require(t.exploration_noise() >= 0, "td3.exploration_noise", "must be >= 0");
  check.Require(t.start_steps() >= 0, "td3.start_steps", "must be >= 0");
  check.Require(t.replay_capacity() >= t.batch_size(), "td3.replay_capacity",
                "must be >= td3.batch_size (" + std::to_string(t.batch_size()) + "), got " +
                    std::to_string(t.replay_capacity()));
  check.InRange(t.threads(), 1, 2, "td3.threads");
  const SacConfig& sac = c.sac();
  check.Positive(sac.alpha_lr(), "sac.alpha_lr");
  check.Positive(sac.initial_alpha(), "sac.initial_alpha");
  // exp(log_std) must stay a float: e^20 is 5e8.
  check.InRange(sac.log_std_min(), -100.0, 20.0, "sac.log_std_min");
  check.InRange(sac.log_std_max(), -100.0, 20.0, "sac.log_std_max");
  check.Require(sac.log_std_min() < sac.log_std_max(), "sac.log_std_min",
                "must be < sac.log_std_max (" + NumberText(sac.log_std_max()) + "), got " +
                    NumberText(sac.log_std_min()));

  const ErlConfig& erl = c.erl();
  check.InRange(erl.population_size(), 2, kMaxPopulation, "erl.population_size");
  check.Require(erl.elite_fraction() >= 0 && erl.elite_fraction() < 1, "erl.elite_fraction",
                "must be in [0, 1), got " + NumberText(erl.elite_fraction()));
  // Elitism copies each elite into a slot neither elite nor selected; past half of the population there may be
  // none left, and an elite would overwrite another's copy (their code fails there).
  check.Require(2 * ErlElites(erl) <= erl.population_size(), "erl.elite_fraction",
                "gives " + std::to_string(ErlElites(erl)) + " elites of " + std::to_string(erl.population_size()) +
                    ": at most half of erl.population_size can be elites");
  check.InRange(erl.episodes_per_actor(), 1, kMaxErlEpisodesPerActor, "erl.episodes_per_actor");
  check.Positive(erl.sync_period(), "erl.sync_period");
  check.Positive(erl.tournament_size(), "erl.tournament_size");
  for (const auto& [value, field] : {std::pair{erl.crossover_probability(), "erl.crossover_probability"},
                                     std::pair{erl.mutation_probability(), "erl.mutation_probability"},
                                     std::pair{erl.mutation_fraction(), "erl.mutation_fraction"},
                                     std::pair{erl.super_mutation_probability(), "erl.super_mutation_probability"},
                                     std::pair{erl.reset_probability(), "erl.reset_probability"}})
    check.InRange(value, 0.0, 1.0, field);
  check.Require(erl.super_mutation_probability() + erl.reset_probability() <= 1, "erl.reset_probability",
                "with erl.super_mutation_probability must be <= 1");
  check.Require(erl.mutation_strength() >= 0, "erl.mutation_strength", "must be >= 0");
  check.Require(erl.super_mutation_strength() >= 0, "erl.super_mutation_strength", "must be >= 0");
  check.Require(erl.weight_limit() > 0 && erl.weight_limit() <= std::numeric_limits<float>::max(), "erl.weight_limit",
                "must be in (0, the largest float], got " + NumberText(erl.weight_limit()));
  check.Require(erl.learner() == TD3 || erl.learner() == DDPG, "erl.learner",
                "must be TD3 or DDPG, got " + Algorithm_Name(erl.learner()));

  const CemRlConfig& cem = c.cemrl();
  check.InRange(cem.population_size(), 2, kMaxPopulation, "cemrl.population_size");
  check.Require(cem.population_size() % 2 == 0, "cemrl.population_size",
                "must be even (antithetic pairs), got " + std::to_string(cem.population_size()));
  check.InRange(cem.trained_individuals(), 0, cem.population_size(), "cemrl.trained_individuals");
  check.InRange(cem.parents(), 1, cem.population_size(), "cemrl.parents");
  for (const auto& [value, field] : {std::pair{cem.initial_variance(), "cemrl.initial_variance"},
                                     std::pair{cem.damping(), "cemrl.damping"},
                                     std::pair{cem.damping_limit(), "cemrl.damping_limit"}})
    check.Require(std::isfinite(value) && value > 0, field, "must be positive and finite, got " + NumberText(value));
  check.Require(cem.damping_decay() >= 0 && cem.damping_decay() < 1, "cemrl.damping_decay",
                "must be in [0, 1), got " + NumberText(cem.damping_decay()));
  check.Require(cem.gradient_start_steps() >= 0, "cemrl.gradient_start_steps", "must be >= 0");

  const LcerlConfig& l = c.lcerl();
  check.InRange(l.delta(), 0.0, 1.0, "lcerl.delta");
  check.InRange(l.early_stop_fraction(), 0.0, 1.0, "lcerl.early_stop_fraction");
  if (l.early_stop_fraction() > 0)
    check.Require(l.early_stop_fraction() > (l.late_start() ? l.delta() : 0.0), "lcerl.early_stop_fraction",
                  "must be after the late-start gate (lcerl.delta)");
  check.InRange(l.population_size(), 1, kMaxPopulation, "lcerl.population_size");
  check.Positive(l.clusters(), "lcerl.clusters");
  check.Require(l.clusters() <= l.population_size(), "lcerl.clusters",
                "K must be <= lcerl.population_size N (" + std::to_string(l.population_size()) + "), got " +
                    std::to_string(l.clusters()));
  check.Require(l.archive_size() >= l.clusters(), "lcerl.archive_size",
                "must be >= lcerl.clusters (" + std::to_string(l.clusters()) + "), got " +
                    std::to_string(l.archive_size()));
  check.Positive(l.cluster_states(), "lcerl.cluster_states");
  check.Positive(l.kmeans_restarts(), "lcerl.kmeans_restarts");
  check.Positive(l.kmeans_max_iterations(), "lcerl.kmeans_max_iterations");
  check.Positive(l.mutation_sigma(), "lcerl.mutation_sigma");
  check.Require(l.secondary_sigma_factor() >= 1, "lcerl.secondary_sigma_factor", "must be >= 1");
  check.Positive(l.personal_buffer(), "lcerl.personal_buffer");
  check.Positive(l.sensitivity_states(), "lcerl.sensitivity_states");
  check.Require(l.sensitivity_states() <= l.personal_buffer(), "lcerl.sensitivity_states",
                "drawn without replacement from lcerl.personal_buffer (" + std::to_string(l.personal_buffer()) +
                    "), so must not exceed it");
  check.Require(l.sgd_steps() >= 0, "lcerl.sgd_steps", "must be >= 0");
  check.Positive(l.sgd_lr(), "lcerl.sgd_lr");
  check.Positive(l.sgd_batch(), "lcerl.sgd_batch");
  check.InRange(l.fitness_episodes(), 1, kMaxEpisodesPerEvaluation, "lcerl.fitness_episodes");
  check.InRange(l.final_eval_episodes(), 1, kMaxEpisodesPerEvaluation, "lcerl.final_eval_episodes");
  check.Require(std::isfinite(l.elite_exploration_noise()) && l.elite_exploration_noise() >= 0,
                "lcerl.elite_exploration_noise", "must be >= 0 (0 = noise-free elites)");
  if (l.archive_reevaluation())
    check.Require(l.clustering(), "lcerl.archive_reevaluation", "needs lcerl.clustering (without it there is no archive)");

  // delta * budget and the step counters stay far from int64's end.
  check.InRange(c.budget().counted_steps(), int64_t{1}, kMaxBudgetSteps, "budget.counted_steps");
  check.Positive(c.eval().interval_steps(), "eval.interval_steps");
  check.InRange(c.eval().episodes(), 1, kMaxEpisodesPerEvaluation, "eval.episodes");

  check.Positive(c.service().workers(), "service.workers");
  check.Positive(c.service().tasks_per_worker(), "service.tasks_per_worker");
  check.InRange(c.service().transition_batch(), 1, 4096, "service.transition_batch");
  check.InRange(c.service().elite_window(), 1, kLearnerEliteInbox / 2, "service.elite_window");
  check.Positive(c.service().worker_lease_seconds(), "service.worker_lease_seconds");
  check.Require(c.service().update_to_data_ratio() > 0 && c.service().update_to_data_ratio() <= 1000,
                "service.update_to_data_ratio", "must be in (0, 1000] (TD3 updates per counted step)");
  check.Positive(c.service().task_timeout_seconds(), "service.task_timeout_seconds");
  check.Require(c.service().wait_warning_seconds() > 0 && c.service().wait_warning_seconds() <= 86400,
                "service.wait_warning_seconds", "must be in (0, 86400] seconds, got " + Text(c.service().wait_warning_seconds()));
  check.Require(c.service().worker_idle_exit_seconds() >= 0, "service.worker_idle_exit_seconds",
                "must be >= 0 (0 = wait for a coordinator however long)");
  check.Require(c.service().reachability_wait_seconds() >= 0 && c.service().reachability_wait_seconds() <= 3600,
                "service.reachability_wait_seconds",
                "must be in [0, 3600] seconds, got " + Text(c.service().reachability_wait_seconds()));
  check.Require(c.service().rejoin_seconds() >= 0 && c.service().rejoin_seconds() <= 86400, "service.rejoin_seconds",
                "must be in [0, 86400] seconds (0 = never rejoin), got " + Text(c.service().rejoin_seconds()));

  check.InRange(c.dds().domain(), 0, kMaxDdsDomain, "dds.domain");
  if (!c.dds().discovery_server().empty())
    check.Require(IsHostPort(c.dds().discovery_server()), "dds.discovery_server",
                  "expected HOST:PORT, got '" + c.dds().discovery_server() + "'");
  check.Require(c.dds().shm_transport() || c.dds().udp_transport(), "dds.udp_transport",
                "at least one of dds.shm_transport and dds.udp_transport must be on");
  if (!c.dds().xml_profile().empty()) {
    std::error_code ec;
    check.Require(std::filesystem::is_regular_file(c.dds().xml_profile(), ec), "dds.xml_profile",
                  "'" + c.dds().xml_profile() + "' is not a readable file");
  }
  check.Require(c.dds().socket_buffer_bytes() >= 65536, "dds.socket_buffer_bytes", "must be >= 65536");
  check.Require(c.checkpoint().interval_steps() >= 0, "checkpoint.interval_steps", "must be >= 0");
  check.Require(!c.output_dir().empty(), "output_dir", "must not be empty");
  return check.status();
}

StatusOr<RunConfig> LoadRunConfig(const std::string& path, const std::vector<std::string>& overrides) {
  RunConfig config;
  if (!path.empty()) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
      return Status::InvalidArgument(path + ": a directory, not a config file (give the run's config.pbtxt)");
    std::ifstream in(path);
    if (!in) return Status::NotFound(path + ": cannot open config file");
    std::stringstream text;
    text << in.rdbuf();
    if (Status s = ParseRunConfigText(text.str(), path, &config); !s.ok()) return s;
  }
  for (const std::string& o : overrides)
    if (Status s = ApplyOverride(o, &config); !s.ok()) return s;
  std::string source = path.empty() ? "(defaults)" : path;
  if (!overrides.empty()) source += " with --set";
  if (Status s = ValidateRunConfig(config, source); !s.ok()) return s;
  return config;
}

void FillDefaults(RunConfig* config) { FillDefaultsOf(config); }

int ErlElites(const ErlConfig& erl) {
  return std::max(1, static_cast<int>(erl.elite_fraction() * erl.population_size()));
}

bool IsPopulationAlgorithm(Algorithm algorithm) {
  return algorithm == LCERL || algorithm == ERL || algorithm == CEMRL;
}

bool ServiceRuns(Algorithm algorithm) { return algorithm == LCERL || algorithm == ERL; }

double EliteExplorationNoise(const RunConfig& config) {
  return config.algorithm() == LCERL ? config.lcerl().elite_exploration_noise() : 0.0;
}

std::string DefiningConfigText(const RunConfig& config) {
  RunConfig defining;
  defining.set_seed(config.seed());
  defining.set_algorithm(config.algorithm());
  *defining.mutable_task() = config.task();
  *defining.mutable_td3() = config.td3();
  *defining.mutable_sac() = config.sac();
  *defining.mutable_erl() = config.erl();
  *defining.mutable_cemrl() = config.cemrl();
  *defining.mutable_lcerl() = config.lcerl();
  *defining.mutable_budget() = config.budget();
  *defining.mutable_eval() = config.eval();
  return EffectiveConfigText(defining);
}

std::string NormalizeDefiningConfigText(const std::string& text) {
  RunConfig parsed;
  if (!google::protobuf::TextFormat::ParseFromString(text, &parsed)) return text;
  return DefiningConfigText(parsed);
}

std::string EffectiveRunId(const RunConfig& config) {
  if (!config.run_id().empty()) return config.run_id();
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(StableHash(DefiningConfigText(config))));
  return std::string("run-") + hex;
}

std::string EffectiveConfigText(const RunConfig& config) {
  RunConfig filled = config;
  FillDefaults(&filled);
  std::string text;
  google::protobuf::TextFormat::Printer printer;
  printer.PrintToString(filled, &text);
  return text;
}

}  // namespace lcerl::config
