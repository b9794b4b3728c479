#include "common/io/metrics_writer.h"

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string_view>

#include "common/io/tf_event.pb.h"
#include "common/io/tfrecord.h"
#include "common/util/text.h"

namespace lcerl::io {

namespace {

// The step of a CSV row "wall_time,step,tag,value"; nullopt if the line is not one.
std::optional<int64_t> RowStep(std::string_view line) {
  const size_t comma = line.find(',');
  if (comma == std::string_view::npos) return std::nullopt;
  int64_t step = 0;
  const auto [end, error] = std::from_chars(line.data() + comma + 1, line.data() + line.size(), step);
  if (error != std::errc() || end == line.data() + line.size() || *end != ',') return std::nullopt;
  return step;
}

// A value as %.17g writes it, "nan" and "inf" included; nullopt for anything else.
std::optional<double> ParseDouble(std::string_view cell) {
  if (cell.empty()) return std::nullopt;
  const std::string text(cell);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return v;
}

}  // namespace

StatusOr<std::vector<MetricRow>> ParseMetricsCsv(const std::string& text, const std::string& path) {
  std::vector<MetricRow> rows;
  int line_number = 0;
  for (size_t start = 0; start < text.size();) {
    const size_t nl = text.find('\n', start);
    if (nl == std::string::npos) break;
    std::string_view line(text.data() + start, nl - start);
    start = nl + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (++line_number == 1) {
      if (line != "wall_time,step,tag,value")
        return Status::InvalidArgument(path + ": line 1: expected the header wall_time,step,tag,value");
      continue;
    }
    const auto bad = [&](const char* what) {
      return Status::InvalidArgument(path + ": line " + std::to_string(line_number) + ": " + what);
    };
    const size_t c1 = line.find(','), c2 = line.find(',', c1 + 1), c3 = line.rfind(',');
    if (c1 == std::string_view::npos || c2 == std::string_view::npos || c3 <= c2)
      return bad("expected 4 fields: wall_time,step,tag,value");
    MetricRow row;
    const std::optional<double> wall = ParseDouble(line.substr(0, c1));
    const std::optional<int64_t> step = RowStep(line);
    const std::optional<double> value = ParseDouble(line.substr(c3 + 1));
    if (!wall) return bad("wall_time is not a number");
    if (!step) return bad("step is not an integer");
    if (!value) return bad("value is not a number");
    row.wall_time = *wall, row.step = *step, row.value = *value;
    row.tag = std::string(line.substr(c2 + 1, c3 - c2 - 1));
    if (row.tag.empty()) return bad("empty tag");
    rows.push_back(std::move(row));
  }
  if (line_number == 0) return Status::InvalidArgument(path + ": empty (no header line)");
  return rows;
}

Status CutMetricsAfterStep(const std::string& run_dir, const std::string& role, int64_t step) {
  const std::string dir = run_dir + "/metrics";
  std::error_code ec;
  const std::string csv_path = dir + "/" + role + ".csv";
  if (std::filesystem::exists(csv_path, ec)) {
    auto text = ReadTextFile(csv_path);
    if (!text.ok()) return text.status();
    std::string kept;
    // Line by line; the header and every whole row of a step <= step stay. A row is wall_time,step,tag,value.
    for (size_t start = 0; start < text->size();) {
      const size_t nl = text->find('\n', start);
      if (nl == std::string::npos) break;  // a line the crash cut short
      const std::string_view line(text->data() + start, nl - start);
      const std::optional<int64_t> row_step = RowStep(line);
      if (start == 0 || (row_step && *row_step <= step)) kept.append(line).push_back('\n');
      start = nl + 1;
    }
    if (Status s = WriteTextFileAtomically(csv_path, kept); !s.ok()) return s;
  }
  const std::string event_dir = dir + "/" + role;
  if (!std::filesystem::is_directory(event_dir, ec)) return Status::OK();
  for (const auto& entry : std::filesystem::directory_iterator(event_dir, ec)) {
    if (!entry.is_regular_file() || entry.path().filename().string().rfind("events.out.tfevents.", 0) != 0) continue;
    const std::string path = entry.path().string();
    auto bytes = ReadTextFile(path);
    if (!bytes.ok()) return bytes.status();
    std::string kept;
    for (const std::string& record : DecodeIntactRecords(*bytes)) {
      tfevents::Event event;
      if (!event.ParseFromString(record)) break;
      if (!event.has_summary() || event.step() <= step) kept += EncodeRecord(record);
    }
    if (Status s = WriteTextFileAtomically(path, kept); !s.ok()) return s;
  }
  return Status::OK();
}

StatusOr<std::unique_ptr<MetricsWriter>> MetricsWriter::Open(const std::string& run_dir, const std::string& role) {
  if (role.empty() || role.find_first_of("/\\") != std::string::npos)
    return Status::InvalidArgument("metrics role '" + role + "': must be a non-empty file name");
  const std::string dir = run_dir + "/metrics";
  auto events = EventFileWriter::Create(dir + "/" + role);
  if (!events.ok()) return events.status();
  std::string csv_path = dir + "/" + role + ".csv";
  std::FILE* csv = std::fopen(csv_path.c_str(), "ab");
  if (csv == nullptr) return Status::IOError(csv_path + ": cannot open: " + std::strerror(errno));
  // Append mode: the position is the end, so an empty file is one that has no header yet.
  std::fseek(csv, 0, SEEK_END);
  if (std::ftell(csv) == 0 && (std::fputs("wall_time,step,tag,value\n", csv) < 0 || std::fflush(csv) != 0)) {
    std::fclose(csv);
    return Status::IOError(csv_path + ": write failed: " + std::strerror(errno));
  }
  return std::unique_ptr<MetricsWriter>(new MetricsWriter(std::move(csv_path), csv, std::move(*events)));
}

MetricsWriter::~MetricsWriter() { std::fclose(csv_); }

Status MetricsWriter::Write(int64_t step, const std::vector<Scalar>& scalars) {
  return Write(step, UnixSeconds(), scalars);
}

Status MetricsWriter::Write(int64_t step, double wall_time, const std::vector<Scalar>& scalars) {
  for (const Scalar& s : scalars)
    if (s.tag.empty() || s.tag.find_first_of(",\"\r\n") != std::string::npos)
      return Status::InvalidArgument("metrics tag '" + s.tag + "': must be non-empty, without , \" or line breaks");
  std::lock_guard<std::mutex> lock(mu_);
  for (const Scalar& s : scalars)
    if (std::fprintf(csv_, "%.17g,%lld,%s,%.17g\n", wall_time, static_cast<long long>(step), s.tag.c_str(),
                     s.value) < 0)
      return Status::IOError(csv_path_ + ": write failed: " + std::strerror(errno));
  if (std::fflush(csv_) != 0) return Status::IOError(csv_path_ + ": write failed: " + std::strerror(errno));
  return events_->WriteScalars(step, wall_time, scalars);
}

}  // namespace lcerl::io
