// CurveRows: the service's learning curve (curve.csv), row by row. The learner measures the RL actor at each
// eval.interval_steps; every row also shows the best archive actor's return, which a worker measures with one
// MEASURE task per actor (a pure function of the actor and the evaluation seed, so every row that shows the same
// actor shows the same numbers, and the actor is measured once). Rows are written in the order the learner measured
// them, each as soon as its best-archive measurement is in.
//
// No DDS and no clock: the measurement is asked for and collected, and the rows written, through Ports (the
// coordinator service's tasks and files; hand-written fakes in tests). Not thread-safe.
#pragma once

#include <cstdint>
#include <deque>
#include <map>

#include "common/io/run_records.h"
#include "common/util/status.h"
#include "coordinator/curve_rows_state.pb.h"
#include "coordinator/lcerl_driver.h"

namespace lcerl::coordinator {

class CurveRows {
 public:
  class Ports {
   public:
    virtual ~Ports() = default;
    // Starts the measurement of actor; returns its handle (a task id, never 0).
    virtual uint64_t SubmitMeasure(const DriverActor& actor) = 0;
    // Whether measurement `handle` is in, without waiting.
    virtual bool MeasureDone(uint64_t handle) = 0;
    // Its result, waiting for it if needed (and then forgetting the handle).
    virtual Status TakeMeasure(uint64_t handle, PolicyReturn* result) = 0;
    // Appends one finished row to the curve (the port sets wall_seconds).
    virtual Status WriteRow(io::CurveRow row) = 0;
  };

  explicit CurveRows(Ports* ports) : ports_(ports) {}

  // The actor later rows show as the best archive actor; a new one is measured when the next row needs it.
  void BestArchiveChanged(const DriverActor& best);
  // A learner measurement of the RL actor at counted step `counted_steps` (total: every env step so far). Starts the
  // best-archive measurement that this row waits for, if it is not started.
  void Add(int64_t counted_steps, int64_t total_env_steps, PolicyReturn rl);
  // Writes the rows whose measurements are in, in order, and stops at the first that waits; with all, waits for
  // every one (end of training, checkpoints).
  Status Flush(bool all);

  size_t pending() const { return rows_.size(); }
  int64_t last_row_step() const { return state_.last_row_step(); }  // -1 before the first row
  double last_rl_return() const { return state_.last_rl_return(); }

  // For a checkpoint, taken after Flush(true) (no row pending): the current best actor and its measurement.
  const CurveRowsState& state() const { return state_; }
  // Back from a checkpoint (actor_size: the network's parameter count, checked).
  Status Restore(const CurveRowsState& state, size_t actor_size);

 private:
  struct Row {
    io::CurveRow row;
    uint64_t measure = 0;  // the best-archive measurement this row waits for; 0: none (no actor, or already in)
  };

  Ports* ports_;
  // What a checkpoint keeps, held in its own message: the current best actor (whose measurement is handle_, or in
  // state_ once measured) and the last row.
  CurveRowsState state_;
  uint64_t handle_ = 0;  // the current actor's measurement; 0 until submitted
  std::map<uint64_t, PolicyReturn> results_;  // measurements taken, by handle (one per best actor)
  std::deque<Row> rows_;
};

}  // namespace lcerl::coordinator
