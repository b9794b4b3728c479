// CurveRows over hand-written ports: rows in the learner's order, each waiting for its best-archive measurement,
// one measurement per actor, and the checkpoint state back.
#include "coordinator/curve_rows.h"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <vector>

namespace lcerl::coordinator {
namespace {

// Measurements are "in" once the test says so; the return of actor id k is 100 k (std k).
class FakePorts : public CurveRows::Ports {
 public:
  uint64_t SubmitMeasure(const DriverActor& actor) override {
    submitted.push_back(actor.id);
    submitted_params.push_back(actor.params);
    actor_of[++last_handle] = actor.id;
    return last_handle;
  }
  bool MeasureDone(uint64_t handle) override { return done.count(handle) > 0; }
  Status TakeMeasure(uint64_t handle, PolicyReturn* result) override {
    taken.push_back(handle);
    if (fail_take) return Status::Unavailable("stopped");
    const double k = static_cast<double>(actor_of.at(handle));
    *result = {100 * k, k};
    return Status::OK();
  }
  Status WriteRow(io::CurveRow row) override {
    rows.push_back(row);
    return Status::OK();
  }

  uint64_t last_handle = 0;
  std::map<uint64_t, int64_t> actor_of;
  std::set<uint64_t> done;
  std::vector<int64_t> submitted;
  std::vector<std::vector<float>> submitted_params;
  std::vector<uint64_t> taken;
  std::vector<io::CurveRow> rows;
  bool fail_take = false;
};

DriverActor ActorWithId(int64_t id) { return DriverActor{id, 1.5 * id, {0.25f, -0.5f, static_cast<float>(id)}}; }

TEST(CurveRows, RowsBeforeTheFirstArchiveActorAreWrittenAtOnceWithoutOne) {
  FakePorts ports;
  CurveRows curve(&ports);
  curve.Add(5000, 5400, {12.5, 1.5});
  ASSERT_TRUE(curve.Flush(false).ok());
  ASSERT_EQ(ports.rows.size(), 1u);
  EXPECT_EQ(ports.rows[0].counted_steps, 5000);
  EXPECT_EQ(ports.rows[0].total_env_steps, 5400);
  EXPECT_DOUBLE_EQ(ports.rows[0].rl_return_mean, 12.5);
  EXPECT_DOUBLE_EQ(ports.rows[0].rl_return_std, 1.5);
  EXPECT_FALSE(ports.rows[0].has_best_archive);
  EXPECT_TRUE(ports.submitted.empty());
  EXPECT_EQ(curve.last_row_step(), 5000);
}

TEST(CurveRows, ARowWaitsForItsMeasurementAndLaterRowsWaitBehindIt) {
  FakePorts ports;
  CurveRows curve(&ports);
  curve.Add(5000, 5000, {1, 0});
  curve.BestArchiveChanged(ActorWithId(7));
  curve.Add(10000, 10400, {2, 0});
  curve.Add(15000, 15800, {3, 0});
  EXPECT_EQ(ports.submitted, std::vector<int64_t>({7})) << "one measurement for the two rows that show actor 7";
  EXPECT_EQ(ports.submitted_params[0], ActorWithId(7).params);

  ASSERT_TRUE(curve.Flush(false).ok());
  ASSERT_EQ(ports.rows.size(), 1u) << "only the row without an archive actor is ready";
  EXPECT_EQ(curve.pending(), 2u);
  EXPECT_TRUE(ports.taken.empty()) << "Flush(false) never waits";

  ports.done.insert(1);
  ASSERT_TRUE(curve.Flush(false).ok());
  ASSERT_EQ(ports.rows.size(), 3u);
  for (size_t i = 1; i < 3; ++i) {
    EXPECT_TRUE(ports.rows[i].has_best_archive);
    EXPECT_DOUBLE_EQ(ports.rows[i].best_archive_return_mean, 700);
    EXPECT_DOUBLE_EQ(ports.rows[i].best_archive_return_std, 7);
  }
  EXPECT_EQ(ports.rows[2].counted_steps, 15000);
  EXPECT_EQ(ports.taken, std::vector<uint64_t>({1})) << "taken once, shared by both rows";

  curve.Add(20000, 21000, {4, 0});
  ASSERT_TRUE(curve.Flush(false).ok());
  ASSERT_EQ(ports.rows.size(), 4u) << "the measured actor's numbers go straight into a new row";
  EXPECT_DOUBLE_EQ(ports.rows[3].best_archive_return_mean, 700);
  EXPECT_EQ(ports.submitted.size(), 1u);
}

TEST(CurveRows, ANewBestActorIsMeasuredAndEarlierRowsKeepTheOldOne) {
  FakePorts ports;
  CurveRows curve(&ports);
  curve.BestArchiveChanged(ActorWithId(3));
  curve.Add(5000, 5000, {1, 0});
  curve.BestArchiveChanged(ActorWithId(3));  // the same actor: nothing new to measure
  curve.Add(10000, 10000, {2, 0});
  curve.BestArchiveChanged(ActorWithId(9));
  curve.Add(15000, 15000, {3, 0});
  EXPECT_EQ(ports.submitted, std::vector<int64_t>({3, 9}));
  ports.done.insert(2);  // actor 9's measurement is in, actor 3's is not: nothing may overtake the first row
  ASSERT_TRUE(curve.Flush(false).ok());
  EXPECT_TRUE(ports.rows.empty());
  ASSERT_TRUE(curve.Flush(true).ok()) << "all: waits for every measurement";
  ASSERT_EQ(ports.rows.size(), 3u);
  EXPECT_DOUBLE_EQ(ports.rows[0].best_archive_return_mean, 300);
  EXPECT_DOUBLE_EQ(ports.rows[1].best_archive_return_mean, 300);
  EXPECT_DOUBLE_EQ(ports.rows[2].best_archive_return_mean, 900);
  EXPECT_EQ(curve.pending(), 0u);
}

TEST(CurveRows, AFailedMeasurementStopsTheFlushAndKeepsTheRow) {
  FakePorts ports;
  CurveRows curve(&ports);
  curve.BestArchiveChanged(ActorWithId(2));
  curve.Add(5000, 5000, {1, 0});
  ports.fail_take = true;
  const Status s = curve.Flush(true);
  EXPECT_EQ(s.code(), Status::Code::kUnavailable);
  EXPECT_TRUE(ports.rows.empty());
  EXPECT_EQ(curve.pending(), 1u);
}

TEST(CurveRows, CheckpointStateBringsBackTheActorAndItsMeasurement) {
  FakePorts ports;
  CurveRows curve(&ports);
  curve.BestArchiveChanged(ActorWithId(4));
  curve.Add(5000, 5000, {1, 0});
  ASSERT_TRUE(curve.Flush(true).ok());
  const CurveRowsState measured = curve.state();
  EXPECT_TRUE(measured.measured());
  EXPECT_EQ(measured.best_actor().id(), 4);
  EXPECT_EQ(measured.last_row_step(), 5000);

  FakePorts resumed_ports;
  CurveRows resumed(&resumed_ports);
  ASSERT_TRUE(resumed.Restore(measured, 3).ok());
  EXPECT_EQ(resumed.last_row_step(), 5000);
  resumed.Add(10000, 10000, {2, 0});
  ASSERT_TRUE(resumed.Flush(false).ok());
  ASSERT_EQ(resumed_ports.rows.size(), 1u);
  EXPECT_DOUBLE_EQ(resumed_ports.rows[0].best_archive_return_mean, 400);
  EXPECT_TRUE(resumed_ports.submitted.empty()) << "measured before the checkpoint: not measured again";

  CurveRows wrong_size(&resumed_ports);
  EXPECT_EQ(wrong_size.Restore(measured, 5).code(), Status::Code::kCorruption);
}

TEST(CurveRows, AnActorNotMeasuredBeforeTheCheckpointIsMeasuredAfterIt) {
  FakePorts ports;
  CurveRows curve(&ports);
  curve.BestArchiveChanged(ActorWithId(6));  // no row has needed it yet
  ASSERT_TRUE(curve.Flush(true).ok());
  EXPECT_FALSE(curve.state().measured());
  EXPECT_EQ(curve.state().last_row_step(), -1);

  FakePorts resumed_ports;
  CurveRows resumed(&resumed_ports);
  ASSERT_TRUE(resumed.Restore(curve.state(), 3).ok());
  resumed.Add(5000, 5000, {1, 0});
  EXPECT_EQ(resumed_ports.submitted, std::vector<int64_t>({6}));
  EXPECT_EQ(resumed_ports.submitted_params[0], ActorWithId(6).params);
}

}  // namespace
}  // namespace lcerl::coordinator
