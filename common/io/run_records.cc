#include "common/io/run_records.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace lcerl::io {
namespace {

using google::protobuf::Value;

template <typename T>
std::string IdList(const std::vector<T>& ids) {
  std::string s = "[";
  for (size_t i = 0; i < ids.size(); ++i) {
    if (i > 0) s += ',';
    s += std::to_string(ids[i]);
  }
  return s + "]";
}

// The complete lines of text (a last line without its newline is left out), without '\r', with their numbers.
std::vector<std::pair<int, std::string>> CompleteLines(const std::string& text) {
  std::vector<std::pair<int, std::string>> lines;
  size_t start = 0;
  for (int line_no = 1;; ++line_no) {
    const size_t end = text.find('\n', start);
    if (end == std::string::npos) break;
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.emplace_back(line_no, std::move(line));
    start = end + 1;
  }
  return lines;
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return cells;
    start = comma + 1;
  }
}

// A number written by Num(): %.17g, or "null" for a non-finite value (NaN).
bool ParseNum(const std::string& cell, double* out) {
  if (cell == "null") return *out = NAN, true;
  if (cell.empty()) return false;
  char* end = nullptr;
  *out = std::strtod(cell.c_str(), &end);
  return *end == '\0';
}

// JSON members, by name. Each returns false when the member is missing or of the wrong kind.
class JsonObject {
 public:
  explicit JsonObject(const Value& v) : v_(v) {}
  const Value* Member(const char* name) const {
    if (!v_.has_struct_value()) return nullptr;
    auto it = v_.struct_value().fields().find(name);
    return it == v_.struct_value().fields().end() ? nullptr : &it->second;
  }
  bool Has(const char* name) const { return Member(name) != nullptr; }
  bool Number(const char* name, double* out) const {  // null reads as NaN
    const Value* m = Member(name);
    if (m == nullptr) return false;
    if (m->kind_case() == Value::kNullValue) return *out = NAN, true;
    if (m->kind_case() != Value::kNumberValue) return false;
    return *out = m->number_value(), true;
  }
  bool Integer(const char* name, int64_t* out) const {
    double d = 0;
    if (!Number(name, &d) || !std::isfinite(d) || d != std::floor(d)) return false;
    return *out = static_cast<int64_t>(d), true;
  }
  bool String(const char* name, std::string* out) const {
    const Value* m = Member(name);
    if (m == nullptr || m->kind_case() != Value::kStringValue) return false;
    return *out = m->string_value(), true;
  }
  const google::protobuf::ListValue* List(const char* name) const {
    const Value* m = Member(name);
    return m != nullptr && m->has_list_value() ? &m->list_value() : nullptr;
  }
  template <typename T>
  bool NumberList(const char* name, std::vector<T>* out) const {
    const google::protobuf::ListValue* list = List(name);
    if (list == nullptr) return false;
    out->clear();
    for (const Value& v : list->values()) {
      if (v.kind_case() == Value::kNullValue) {
        out->push_back(static_cast<T>(NAN));
        continue;
      }
      if (v.kind_case() != Value::kNumberValue) return false;
      out->push_back(static_cast<T>(v.number_value()));
    }
    return true;
  }

 private:
  const Value& v_;
};

StatusOr<Value> ParseJsonObject(const std::string& line) {
  Value v;
  if (!google::protobuf::util::JsonStringToMessage(line, &v).ok() || !v.has_struct_value())
    return Status::InvalidArgument("not a JSON object");
  return v;
}

StatusOr<GenerationRecord> ParseGeneration(const std::string& line) {
  auto value = ParseJsonObject(line);
  if (!value.ok()) return value.status();
  const JsonObject o(*value);
  GenerationRecord r;
  auto missing = [](const std::string& what) { return Status::InvalidArgument("no " + what + " (or not a number)"); };
  if (!o.Integer("generation", &r.generation)) return missing("generation");
  if (!o.Integer("counted_steps", &r.counted_steps)) return missing("counted_steps");
  if (!o.Integer("total_env_steps", &r.total_env_steps)) return missing("total_env_steps");
  if (!o.Integer("counted_steps_end", &r.counted_steps_end)) return missing("counted_steps_end");
  if (!o.Integer("total_env_steps_end", &r.total_env_steps_end)) return missing("total_env_steps_end");
  if (!o.Number("f_before", &r.f_before)) return missing("f_before");
  const google::protobuf::ListValue* children = o.List("children");
  if (children == nullptr) return Status::InvalidArgument("no children list");
  for (const Value& v : children->values()) {
    const JsonObject c(v);
    ChildRecord child;
    if (!c.Integer("id", &child.id) || !c.String("operator", &child.op) || !c.Number("fitness", &child.fitness))
      return Status::InvalidArgument("a child without id, operator or fitness");
    child.mutated = c.Has("winner");
    if (child.mutated) {
      const google::protobuf::ListValue* rounds = c.List("rounds");
      if (!c.String("winner", &child.winner) || rounds == nullptr)
        return Status::InvalidArgument("child " + std::to_string(child.id) + ": a winner without rounds");
      for (const Value& rv : rounds->values()) {
        const JsonObject round(rv);
        MutationRoundRecord m;
        if (!round.Number("sigma", &m.sigma) || !round.Number("alpha", &m.alpha) ||
            !round.Number("f_plus", &m.f_plus) || !round.Number("f_minus", &m.f_minus))
          return Status::InvalidArgument("child " + std::to_string(child.id) + ": a round without sigma, alpha, f_plus or f_minus");
        child.rounds.push_back(m);
      }
    }
    r.children.push_back(std::move(child));
  }
  const google::protobuf::ListValue* archive = o.List("archive");
  if (archive == nullptr) return Status::InvalidArgument("no archive list");
  for (const Value& v : archive->values()) {
    const JsonObject a(v);
    ArchiveRecord entry;
    if (!a.Integer("id", &entry.id) || !a.Number("fitness", &entry.fitness))
      return Status::InvalidArgument("an archive entry without id or fitness");
    int64_t cluster = 0;
    if (a.Integer("cluster", &cluster)) r.assignment.push_back(static_cast<int>(cluster));
    r.archive.push_back(entry);
  }
  if (!r.assignment.empty() && r.assignment.size() != r.archive.size())
    return Status::InvalidArgument("a cluster for some archive entries only");
  if (!o.NumberList("evicted", &r.evicted) || !o.NumberList("archive_elites", &r.archive_elites) ||
      !o.NumberList("elites", &r.elites) || !o.NumberList("elite_returns", &r.elite_returns) ||
      !o.NumberList("elite_steps", &r.elite_steps))
    return Status::InvalidArgument("no evicted, archive_elites, elites, elite_returns or elite_steps list");
  return r;
}

}  // namespace

std::string Num(double v) {
  if (!std::isfinite(v)) return "null";
  char text[40];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

std::string CurveHeader() {
  return "counted_steps,total_env_steps,wall_seconds,rl_return_mean,rl_return_std,best_archive_return_mean,"
         "best_archive_return_std\n";
}

std::string CurveLine(const CurveRow& row) {
  const std::string best =
      row.has_best_archive ? Num(row.best_archive_return_mean) + "," + Num(row.best_archive_return_std) : ",";
  char head[96];
  std::snprintf(head, sizeof(head), "%lld,%lld,%.17g,", static_cast<long long>(row.counted_steps),
                static_cast<long long>(row.total_env_steps), row.wall_seconds);
  return head + Num(row.rl_return_mean) + "," + Num(row.rl_return_std) + "," + best + "\n";
}

std::string GenerationJson(const GenerationRecord& r) {
  std::string json = "{\"generation\":" + std::to_string(r.generation) +
                     ",\"counted_steps\":" + std::to_string(r.counted_steps) +
                     ",\"total_env_steps\":" + std::to_string(r.total_env_steps) +
                     ",\"counted_steps_end\":" + std::to_string(r.counted_steps_end) +
                     ",\"total_env_steps_end\":" + std::to_string(r.total_env_steps_end) +
                     ",\"f_before\":" + Num(r.f_before) + ",\"children\":[";
  for (size_t i = 0; i < r.children.size(); ++i) {
    const ChildRecord& c = r.children[i];
    if (i > 0) json += ',';
    json += "{\"id\":" + std::to_string(c.id) + ",\"operator\":\"" + c.op + "\"";
    if (c.mutated) {
      json += ",\"sigma_rounds\":" + std::to_string(c.rounds.size()) + ",\"winner\":\"" + c.winner + "\",\"rounds\":[";
      for (size_t k = 0; k < c.rounds.size(); ++k) {
        const MutationRoundRecord& round = c.rounds[k];
        if (k > 0) json += ',';
        json += "{\"sigma\":" + Num(round.sigma) + ",\"alpha\":" + Num(round.alpha) +
                ",\"f_plus\":" + Num(round.f_plus) + ",\"f_minus\":" + Num(round.f_minus) + "}";
      }
      json += "]";
    }
    json += ",\"fitness\":" + Num(c.fitness) + "}";
  }
  json += "],\"archive\":[";
  for (size_t a = 0; a < r.archive.size(); ++a) {
    if (a > 0) json += ',';
    json += "{\"id\":" + std::to_string(r.archive[a].id) + ",\"fitness\":" + Num(r.archive[a].fitness) +
            (a < r.assignment.size() ? ",\"cluster\":" + std::to_string(r.assignment[a]) : std::string()) + "}";
  }
  json += "],\"evicted\":" + IdList(r.evicted) + ",\"archive_elites\":" + IdList(r.archive_elites) +
          ",\"elites\":" + IdList(r.elites) + ",\"elite_returns\":[";
  for (size_t e = 0; e < r.elite_returns.size(); ++e) {
    if (e > 0) json += ',';
    json += Num(r.elite_returns[e]);
  }
  json += "],\"elite_steps\":" + IdList(r.elite_steps) + "}\n";
  return json;
}

std::string OutputJson(const OutputRecord& r) {
  return "{\"output\":\"" + r.output + "\",\"rl_return_mean\":" + Num(r.rl_return_mean) +
         ",\"rl_return_std\":" + Num(r.rl_return_std) +
         ",\"best_elite_id\":" + (r.has_best_elite ? std::to_string(r.best_elite_id) : std::string("null")) +
         ",\"best_elite_return_mean\":" + (r.has_best_elite ? Num(r.best_elite_return_mean) : std::string("null")) +
         ",\"best_elite_return_std\":" + (r.has_best_elite ? Num(r.best_elite_return_std) : std::string("null")) +
         ",\"counted_steps\":" + std::to_string(r.counted_steps) +
         ",\"total_env_steps\":" + std::to_string(r.total_env_steps) +
         ",\"generations\":" + std::to_string(r.generations) + ",\"counting\":\"" + r.counting +
         "\",\"wall_seconds\":" + Num(r.wall_seconds) + ",\"updates\":" + std::to_string(r.updates) +
         ",\"update_seconds\":" + Num(r.update_seconds) + "}\n";
}

StatusOr<std::vector<CurveRow>> ParseCurveCsv(const std::string& text, const std::string& path) {
  const std::vector<std::pair<int, std::string>> lines = CompleteLines(text);
  if (lines.empty()) return Status::InvalidArgument(path + ": no header line");
  const std::vector<std::string> header = SplitCsvLine(lines[0].second);
  enum { kCounted, kTotal, kWall, kRlMean, kRlStd, kBestMean, kBestStd, kColumns };
  const char* names[kColumns] = {"counted_steps",  "total_env_steps",          "wall_seconds",           "rl_return_mean",
                                 "rl_return_std", "best_archive_return_mean", "best_archive_return_std"};
  size_t col[kColumns];
  for (int k = 0; k < kColumns; ++k) {
    auto it = std::find(header.begin(), header.end(), names[k]);
    if (it == header.end()) return Status::InvalidArgument(path + ": no column " + names[k]);
    col[k] = static_cast<size_t>(it - header.begin());
  }
  std::vector<CurveRow> rows;
  for (size_t i = 1; i < lines.size(); ++i) {
    const auto& [line_no, line] = lines[i];
    if (line.empty()) continue;
    const std::vector<std::string> cells = SplitCsvLine(line);
    double v[kColumns];
    for (int k = 0; k < kColumns; ++k) {
      const std::string cell = col[k] < cells.size() ? cells[col[k]] : "";
      const bool may_be_empty = k == kBestMean || k == kBestStd;  // no archive actor (yet, or TD3/DDPG)
      if (cell.empty() && may_be_empty) {
        v[k] = NAN;
        continue;
      }
      const bool finite_only = k == kCounted || k == kTotal || k == kWall;
      if (!ParseNum(cell, &v[k]) || (finite_only && !std::isfinite(v[k])))
        return Status::InvalidArgument(path + ":" + std::to_string(line_no) + ": " + names[k] + ": not a number: '" +
                                       cell + "'");
    }
    CurveRow row;
    row.counted_steps = static_cast<int64_t>(v[kCounted]);
    row.total_env_steps = static_cast<int64_t>(v[kTotal]);
    row.wall_seconds = v[kWall];
    row.rl_return_mean = v[kRlMean];
    row.rl_return_std = v[kRlStd];
    row.has_best_archive = !cells.empty() && col[kBestMean] < cells.size() && !cells[col[kBestMean]].empty();
    row.best_archive_return_mean = row.has_best_archive ? v[kBestMean] : 0;
    row.best_archive_return_std = row.has_best_archive ? v[kBestStd] : 0;
    rows.push_back(row);
  }
  if (rows.empty()) return Status::InvalidArgument(path + ": no rows");
  return rows;
}

StatusOr<std::vector<GenerationRecord>> ParseGenerationsJsonl(const std::string& text, const std::string& path) {
  std::vector<GenerationRecord> records;
  for (const auto& [line_no, line] : CompleteLines(text)) {
    if (line.empty()) continue;
    auto record = ParseGeneration(line);
    if (!record.ok()) return Status::InvalidArgument(path + ":" + std::to_string(line_no) + ": " + record.status().message());
    records.push_back(std::move(*record));
  }
  return records;
}

StatusOr<OutputRecord> ParseOutputJson(const std::string& text, const std::string& path) {
  auto value = ParseJsonObject(text);
  if (!value.ok()) return Status::InvalidArgument(path + ": " + value.status().message());
  const JsonObject o(*value);
  OutputRecord r;
  r.has_best_elite = o.Member("best_elite_id") != nullptr && o.Member("best_elite_id")->kind_case() != Value::kNullValue;
  const bool ok = o.String("output", &r.output) && o.Number("rl_return_mean", &r.rl_return_mean) &&
                  o.Number("rl_return_std", &r.rl_return_std) && o.Integer("counted_steps", &r.counted_steps) &&
                  o.Integer("total_env_steps", &r.total_env_steps) && o.Integer("generations", &r.generations) &&
                  o.String("counting", &r.counting) && o.Number("wall_seconds", &r.wall_seconds) &&
                  o.Integer("updates", &r.updates) && o.Number("update_seconds", &r.update_seconds) &&
                  (!r.has_best_elite || (o.Integer("best_elite_id", &r.best_elite_id) &&
                                         o.Number("best_elite_return_mean", &r.best_elite_return_mean) &&
                                         o.Number("best_elite_return_std", &r.best_elite_return_std)));
  if (!ok) return Status::InvalidArgument(path + ": a member of output.json is missing or of the wrong type");
  return r;
}

}  // namespace lcerl::io
