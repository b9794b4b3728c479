#include "coordinator/curve_rows.h"

#include <string>

namespace lcerl::coordinator {

void CurveRows::BestArchiveChanged(const DriverActor& best) {
  if (state_.has_best_actor() && state_.best_actor().id() == best.id) return;
  DriverActorState& actor = *state_.mutable_best_actor();
  actor.set_id(best.id);
  actor.set_fitness(best.fitness);
  actor.mutable_params()->Assign(best.params.begin(), best.params.end());
  state_.set_measured(false);
  state_.clear_mean();
  state_.clear_std();
  handle_ = 0;
}

void CurveRows::Add(int64_t counted_steps, int64_t total_env_steps, PolicyReturn rl) {
  Row r;
  r.row.counted_steps = counted_steps;
  r.row.total_env_steps = total_env_steps;
  r.row.rl_return_mean = rl.mean;
  r.row.rl_return_std = rl.std;
  if (state_.has_best_actor()) {
    r.row.has_best_archive = true;
    if (state_.measured()) {
      r.row.best_archive_return_mean = state_.mean();
      r.row.best_archive_return_std = state_.std();
    } else {
      if (handle_ == 0) {
        const DriverActorState& a = state_.best_actor();
        handle_ = ports_->SubmitMeasure(DriverActor{a.id(), a.fitness(), {a.params().begin(), a.params().end()}});
      }
      r.measure = handle_;
    }
  }
  state_.set_last_row_step(counted_steps);
  state_.set_last_rl_return(rl.mean);
  rows_.push_back(std::move(r));
}

Status CurveRows::Flush(bool all) {
  while (!rows_.empty()) {
    Row& r = rows_.front();
    if (r.measure != 0) {
      auto taken = results_.find(r.measure);
      if (taken == results_.end()) {
        if (!all && !ports_->MeasureDone(r.measure)) return Status::OK();
        PolicyReturn m;
        if (Status s = ports_->TakeMeasure(r.measure, &m); !s.ok()) return s;
        taken = results_.emplace(r.measure, m).first;
        if (r.measure == handle_) {
          state_.set_measured(true);
          state_.set_mean(m.mean);
          state_.set_std(m.std);
        }
      }
      r.row.best_archive_return_mean = taken->second.mean;
      r.row.best_archive_return_std = taken->second.std;
    }
    if (Status s = ports_->WriteRow(r.row); !s.ok()) return s;
    rows_.pop_front();
  }
  return Status::OK();
}

Status CurveRows::Restore(const CurveRowsState& state, size_t actor_size) {
  if (state.has_best_actor() && state.best_actor().params_size() != static_cast<int>(actor_size))
    return Status::Corruption("curve's best archive actor has " + std::to_string(state.best_actor().params_size()) +
                              " parameters, the network " + std::to_string(actor_size));
  state_ = state;
  handle_ = 0;  // not measured yet: measured again when a row needs it (no task survives a checkpoint)
  results_.clear();
  rows_.clear();
  return Status::OK();
}

}  // namespace lcerl::coordinator
