#include "coordinator/run_records.h"

#include <cmath>
#include <cstdio>

namespace lcerl::coordinator {
namespace {

template <typename T>
std::string IdList(const std::vector<T>& ids) {
  std::string s = "[";
  for (size_t i = 0; i < ids.size(); ++i) {
    if (i > 0) s += ',';
    s += std::to_string(ids[i]);
  }
  return s + "]";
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

}  // namespace lcerl::coordinator
