#pragma once
// The numbers of a comparison's report as data: results.json (every number of the page;
// docs/compare.md lists the keys) and results.csv (the results table, one row per run).

#include <adaptrace/report/compare_report.h>

#include <nlohmann/json.hpp>
#include <string>

namespace adaptrace {

// The row of run `i`: the keys of results.json's "runs" and of the CSV's columns.
nlohmann::ordered_json CompareRunJson(const CompareReport& report, size_t i);

nlohmann::ordered_json CompareResultsJson(const CompareReport& report);
std::string CompareResultsCsv(const CompareReport& report);

}  // namespace adaptrace
