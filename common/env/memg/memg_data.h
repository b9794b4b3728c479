// The hourly data MEMG-v0 runs on: a year (or any whole number of days) of PV, loads, prices and optionally grid
// CO2, either read from a user's CSV or generated from a seed (the shipped default: nothing is downloaded), and the
// train/test split by day. A MemgSeries is immutable once made and shared read-only by every env instance.
// Thread safety: the functions are pure (apart from reading the file); a const MemgSeries may be read concurrently.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/env/memg/memg_spec.h"
#include "common/util/status.h"

namespace lcerl::env::memg {

// The CSV columns (header names, any order; other columns are ignored). grid_co2 is optional.
inline constexpr const char* kCsvColumns[] = {"timestamp", "pv_norm",    "elec_load_kw", "heat_load_kw",
                                              "price_buy", "price_sell", "grid_co2"};

// Hour t of the data is t = 24 * day + hour; every vector has 24 * days() entries (grid_co2: or none).
struct MemgSeries {
  std::vector<std::string> dates;    // [days] "YYYY-MM-DD" of each day
  std::vector<double> pv_norm;       // PV available per kW of capacity, in [0, 1]
  std::vector<double> elec_load_kw;  // >= 0
  std::vector<double> heat_load_kw;  // >= 0
  std::vector<double> price_buy;     // $/kWh
  std::vector<double> price_sell;    // $/kWh
  std::vector<double> grid_co2;      // kg/kWh, >= 0; empty = MemgParams::grid_co2_kg_per_kwh every hour
  std::string source;                // "synthetic (seed 0)" or the CSV's path

  int days() const { return static_cast<int>(dates.size()); }
};

// Parses CSV text (source names it in errors). Each error names the source, the line and the column, e.g.
//   "a.csv:1: missing column 'heat_load_kw' (header: timestamp,pv_norm,...)"
//   "a.csv:27: column 'pv_norm': 'abc' is not a number"
//   "a.csv:27: timestamp 2023-01-02 03:00 is not one hour after 2023-01-02 01:00 (a gap or a duplicate)"
//   "a.csv: 8759 data rows is not a whole number of days (a multiple of 24)"
// Timestamps are "YYYY-MM-DD HH:MM[:SS]" (or with 'T'), hourly and consecutive, local standard time (no DST
// jumps), the first at 00:00. pv_norm in [0, 1], loads >= 0, prices finite, grid_co2 >= 0.
StatusOr<MemgSeries> ParseMemgCsv(std::string_view text, const std::string& source);
// The same for a file (IOError if it cannot be read).
StatusOr<MemgSeries> LoadMemgCsv(const std::string& path);

// A realistic synthetic year (365 days of 2023) from p.synthetic_seed: PV from the sun's elevation at 40 deg N
// with day-to-day cloudiness, electric load with morning/evening peaks, weekends and cooling, heat load from a
// seasonal temperature with weather noise plus hot water, and p's time-of-use tariff (spec "Cost"). No grid_co2
// column. Deterministic per (seed, tariff): the same on every host.
MemgSeries SyntheticYear(const MemgParams& p);

// The data of a task: the CSV if p.data_csv is set, else the synthetic year.
StatusOr<std::shared_ptr<const MemgSeries>> LoadMemgData(const MemgParams& p);

// Days of the data used for training and for testing, each in calendar order. The first train + test days are
// used; the test days are spread evenly over them (day d is a test day when floor((d+1) T / N) > floor(d T / N),
// N = train + test, T = test), so both sets cover every season. InvalidArgument if the data is too short.
struct DaySplit {
  std::vector<int> train;
  std::vector<int> test;
};
StatusOr<DaySplit> MakeDaySplit(int days_in_data, int train_days, int test_days);

}  // namespace lcerl::env::memg
