// Fuzz target: the MEMG-v0 data loader (common/env/memg/memg_data.h). Data that loads is whole days of hourly rows,
// every series the same length, every number finite and within the loader's bounds.
#include <cmath>
#include <cstdint>
#include <string_view>
#include <vector>

#include "common/env/memg/memg_data.h"
#include "tests/fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  auto series = lcerl::env::memg::ParseMemgCsv(text, "fuzz.csv");
  if (!series.ok()) return 0;
  const size_t hours = series->pv_norm.size();
  FUZZ_CHECK(hours > 0 && hours % 24 == 0);
  FUZZ_CHECK(series->dates.size() == hours / 24);
  FUZZ_CHECK(series->grid_co2.empty() || series->grid_co2.size() == hours);
  for (const std::vector<double>* column : {&series->pv_norm, &series->elec_load_kw, &series->heat_load_kw,
                                            &series->price_buy, &series->price_sell, &series->grid_co2}) {
    FUZZ_CHECK(column->empty() || column->size() == hours);
    for (double v : *column) FUZZ_CHECK(std::isfinite(v) && std::abs(v) <= 1e9);
  }
  for (double v : series->pv_norm) FUZZ_CHECK(v >= 0 && v <= 1);
  return 0;
}
