#include "common/env/memg/memg_data.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "common/rng/rng.h"

namespace lcerl::env::memg {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t start = 0;
  for (;;) {
    size_t comma = line.find(',', start);
    fields.push_back(
        Trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
int64_t DaysFromCivil(int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const int64_t era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<int64_t>(doe) - 719468;
}

bool IsLeap(int y) { return (y % 4 == 0 && y % 100 != 0) || y % 400 == 0; }

// "YYYY-MM-DD HH:MM[:SS]" or with 'T' -> hours since the epoch; false if malformed or not on the hour.
bool ParseTimestamp(std::string_view s, int64_t* hours) {
  int y, mo, d, h, mi, sec = 0;
  char sep;
  int used = -1, used_with_seconds = -1;
  const std::string text(s);
  if (std::sscanf(text.c_str(), "%4d-%2d-%2d%c%2d:%2d%n:%2d%n", &y, &mo, &d, &sep, &h, &mi, &used, &sec,
                  &used_with_seconds) < 6)
    return false;
  // Everything must be read: "2023-03-01 05:00junk" is no timestamp.
  if (used_with_seconds >= 0) used = used_with_seconds;
  if (used != static_cast<int>(text.size()) || (sep != ' ' && sep != 'T')) return false;
  static const int kMonthDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (mo < 1 || mo > 12 || d < 1 || d > kMonthDays[mo - 1] + (mo == 2 && IsLeap(y)) || h < 0 || h > 23) return false;
  if (mi != 0 || sec != 0) return false;
  *hours = DaysFromCivil(y, mo, d) * 24 + h;
  return true;
}

std::string DateOf(int64_t hours) {
  // civil_from_days (H. Hinnant).
  int64_t z = hours / 24 + 719468;
  const int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  const unsigned d = doy - (153 * mp + 2) / 5 + 1;
  const unsigned m = mp < 10 ? mp + 3 : mp - 9;
  const int64_t y = static_cast<int64_t>(yoe) + era * 400 + (m <= 2);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%04lld-%02u-%02u", static_cast<long long>(y), m, d);
  return buf;
}

bool ParseNumber(std::string_view s, double* value) {
  if (s.empty()) return false;
  const std::string text(s);
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(text.c_str(), &end);
  return *end == '\0' && errno == 0 && std::isfinite(*value);
}

// Far above any microgrid's kW or price per kWh, far below where the cost sums overflow: 1e300 kW is a typo.
constexpr double kMaxCsvMagnitude = 1e9;

double Bump(double x, double centre, double width) {
  const double z = (x - centre) / width;
  return std::exp(-0.5 * z * z);
}

}  // namespace

StatusOr<MemgSeries> ParseMemgCsv(std::string_view text, const std::string& source) {
  MemgSeries out;
  out.source = source;
  // A spreadsheet's "CSV UTF-8" starts with a byte-order mark; without this its first column is not 'timestamp'.
  constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";
  if (text.starts_with(kUtf8Bom)) text.remove_prefix(kUtf8Bom.size());
  std::vector<std::string_view> lines;
  for (size_t start = 0; start < text.size();) {
    size_t nl = text.find('\n', start);
    lines.push_back(text.substr(start, nl == std::string_view::npos ? std::string_view::npos : nl - start));
    if (nl == std::string_view::npos) break;
    start = nl + 1;
  }
  if (lines.empty() || Trim(lines[0]).empty()) return Status::InvalidArgument(source + ":1: empty file: no header");

  const std::vector<std::string_view> header = SplitFields(lines[0]);
  // Column index of each of kCsvColumns, -1 if absent.
  int column[7];
  for (int c = 0; c < 7; ++c) {
    column[c] = -1;
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == kCsvColumns[c]) column[c] = static_cast<int>(i);
    if (column[c] < 0 && c < 6)
      return Status::InvalidArgument(source + ":1: missing column '" + kCsvColumns[c] +
                                     "' (header: " + std::string(Trim(lines[0])) + ")");
  }
  const bool has_co2 = column[6] >= 0;
  std::vector<double>* series[7] = {nullptr,        &out.pv_norm,    &out.elec_load_kw, &out.heat_load_kw,
                                    &out.price_buy, &out.price_sell, &out.grid_co2};

  int64_t first_hour = 0, previous_hour = 0;
  std::string previous_stamp;
  size_t rows = 0;
  for (size_t li = 1; li < lines.size(); ++li) {
    if (Trim(lines[li]).empty()) continue;
    const std::string where = source + ":" + std::to_string(li + 1) + ": ";
    const std::vector<std::string_view> f = SplitFields(lines[li]);
    if (f.size() != header.size())
      return Status::InvalidArgument(where + std::to_string(f.size()) + " fields, the header has " +
                                     std::to_string(header.size()));
    int64_t hour = 0;
    const std::string_view stamp = f[column[0]];
    if (!ParseTimestamp(stamp, &hour))
      return Status::InvalidArgument(where + "column 'timestamp': '" + std::string(stamp) +
                                     "' is not an hourly YYYY-MM-DD HH:00 timestamp");
    if (rows == 0) {
      if (hour % 24 != 0)
        return Status::InvalidArgument(where + "column 'timestamp': the data must start at 00:00 (got '" +
                                       std::string(stamp) + "'), so that episodes are calendar days");
      first_hour = hour;
    } else if (hour != previous_hour + 1) {
      return Status::InvalidArgument(where + "column 'timestamp': " + std::string(stamp) + " is not one hour after " +
                                     previous_stamp + " (a gap or a duplicate)");
    }
    previous_hour = hour;
    previous_stamp = std::string(stamp);
    for (int c = 1; c < 7; ++c) {
      if (column[c] < 0) continue;
      double v = 0;
      const std::string_view field = f[column[c]];
      const std::string name = std::string("column '") + kCsvColumns[c] + "': '" + std::string(field) + "' ";
      if (!ParseNumber(field, &v)) return Status::InvalidArgument(where + name + "is not a number");
      if (std::abs(v) > kMaxCsvMagnitude) return Status::InvalidArgument(where + name + "is out of range (above 1e9)");
      if (c == 1 && !(v >= 0 && v <= 1)) return Status::InvalidArgument(where + name + "must be in [0, 1]");
      if ((c == 2 || c == 3 || c == 6) && v < 0) return Status::InvalidArgument(where + name + "must be >= 0");
      series[c]->push_back(v);
    }
    if (hour % 24 == 0) out.dates.push_back(DateOf(hour));
    ++rows;
  }
  if (rows == 0) return Status::InvalidArgument(source + ": no data rows");
  if (rows % kHoursPerDay != 0)
    return Status::InvalidArgument(source + ": " + std::to_string(rows) +
                                   " data rows is not a whole number of days (a multiple of 24)");
  (void)first_hour;
  if (!has_co2) out.grid_co2.clear();
  return out;
}

StatusOr<MemgSeries> LoadMemgCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IOError(path + ": cannot open the MEMG data file (task.memg.data_csv)");
  // A device or a pipe (/dev/zero, /dev/stdin) would be read forever; a year of hourly rows is under 1 MB.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return Status::IOError(path + ": not a regular file (task.memg.data_csv must name a CSV file)");
  constexpr uintmax_t kMaxCsvBytes = uintmax_t{1} << 30;
  if (std::filesystem::file_size(path, ec) > kMaxCsvBytes)
    return Status::IOError(path + ": larger than 1 GiB, not an hourly MEMG data file (task.memg.data_csv)");
  std::stringstream text;
  text << in.rdbuf();
  return ParseMemgCsv(text.str(), path);
}

MemgSeries SyntheticYear(const MemgParams& p) {
  constexpr int kDays = 365;
  constexpr double kPi = std::numbers::pi;
  constexpr double kLatitude = 40.0 * kPi / 180.0;
  const int64_t first_hour = DaysFromCivil(2023, 1, 1) * 24;
  MemgSeries out;
  out.source = "synthetic (seed " + std::to_string(p.synthetic_seed) + ")";
  // Separate streams, so that changing one model's noise leaves the others' draws as they were.
  Rng weather = Rng::Stream(p.synthetic_seed, "memg-synthetic-weather");
  Rng noise = Rng::Stream(p.synthetic_seed, "memg-synthetic-hourly-noise");
  double cloud_state = weather.Normal(), temp_state = weather.Normal();
  for (int d = 0; d < kDays; ++d) {
    out.dates.push_back(DateOf(first_hour + 24 * d));
    const double doy = d + 1;
    const double season = std::cos(2 * kPi * (doy - 15) / 365.0);  // +1 mid-January, -1 mid-July
    // Day-to-day weather persists (AR(1)): cloudy and cold spells last a few days.
    cloud_state = 0.6 * cloud_state + 0.8 * weather.Normal();
    temp_state = 0.8 * temp_state + 0.6 * weather.Normal();
    const double cloud = 1.0 / (1.0 + std::exp(-(1.3 * cloud_state + 0.6 * season - 0.4)));
    const double clearness = 1.0 - 0.75 * cloud;
    const double day_temp_c = 12.0 - 11.0 * std::cos(2 * kPi * (doy - 20) / 365.0) + 3.5 * temp_state;
    const double declination = 23.44 * kPi / 180.0 * std::sin(2 * kPi * (284 + doy) / 365.0);
    const bool weekend = d % 7 == 0 || d % 7 == 6;  // 2023-01-01 was a Sunday
    for (int h = 0; h < kHoursPerDay; ++h) {
      const double x = h + 0.5;  // the hour's midpoint
      const double hour_angle = (x - 12.0) * 15.0 * kPi / 180.0;
      const double sin_elevation = std::sin(kLatitude) * std::sin(declination) +
                                   std::cos(kLatitude) * std::cos(declination) * std::cos(hour_angle);
      const double clear_sky = sin_elevation > 0 ? std::pow(sin_elevation, 1.15) : 0.0;
      out.pv_norm.push_back(std::clamp(clear_sky * clearness * (1.0 + 0.08 * noise.Normal()), 0.0, 1.0));

      const double temp_c = day_temp_c + 4.0 * std::sin(2 * kPi * (x - 9.0) / 24.0);  // warmest mid-afternoon
      const double shape = 0.62 + 0.30 * Bump(x, 9.5, 2.5) + 0.15 * Bump(x, 14.0, 3.0) + 0.38 * Bump(x, 19.0, 2.2);
      const double cooling_kw = 70.0 * std::max(0.0, temp_c - 22.0);
      const double elec = (2200.0 * shape * (weekend ? 0.85 : 1.0) + cooling_kw) * (1.0 + 0.04 * noise.Normal());
      out.elec_load_kw.push_back(std::max(0.0, elec));

      const double occupancy = 0.7 + 0.3 * std::min(1.0, Bump(x, 7.0, 2.0) + Bump(x, 19.0, 2.5));
      const double space_kw = 150.0 * std::max(0.0, 17.0 - temp_c) * occupancy;
      const double hot_water_kw = 300.0 * (0.6 + 0.8 * Bump(x, 7.5, 1.5) + 0.6 * Bump(x, 20.0, 2.0));
      out.heat_load_kw.push_back(std::max(0.0, (space_kw + hot_water_kw) * (1.0 + 0.05 * noise.Normal())));

      const char band = p.tariff_bands.size() == kHoursPerDay ? p.tariff_bands[h] : 'S';
      const double buy = band == 'O' ? p.price_offpeak : band == 'P' ? p.price_peak : p.price_shoulder;
      out.price_buy.push_back(buy);
      out.price_sell.push_back(p.sell_price_ratio * buy);
    }
  }
  return out;
}

StatusOr<std::shared_ptr<const MemgSeries>> LoadMemgData(const MemgParams& p) {
  if (p.data_csv.empty()) return std::shared_ptr<const MemgSeries>(std::make_shared<MemgSeries>(SyntheticYear(p)));
  StatusOr<MemgSeries> loaded = LoadMemgCsv(p.data_csv);
  if (!loaded.ok()) return loaded.status();
  return std::shared_ptr<const MemgSeries>(std::make_shared<MemgSeries>(std::move(*loaded)));
}

StatusOr<DaySplit> MakeDaySplit(int days_in_data, int train_days, int test_days) {
  if (train_days <= 0 || test_days <= 0)
    return Status::InvalidArgument("train_days and test_days must be > 0, got " + std::to_string(train_days) + " and " +
                                   std::to_string(test_days));
  const int64_t n = static_cast<int64_t>(train_days) + test_days;
  if (n > days_in_data)
    return Status::InvalidArgument("train_days + test_days = " + std::to_string(n) + " but the data has only " +
                                   std::to_string(days_in_data) + " days");
  DaySplit split;
  for (int64_t d = 0; d < n; ++d) {
    if ((d + 1) * test_days / n > d * test_days / n)
      split.test.push_back(static_cast<int>(d));
    else
      split.train.push_back(static_cast<int>(d));
  }
  return split;
}

}  // namespace lcerl::env::memg
