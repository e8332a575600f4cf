#pragma once
/// @file result_writer.hpp
/// @brief A finished run's files in its output folder: result.json and the CSV tables, each
/// written atomically. result.json last: its presence means the run is complete.
#include <string>
#include <utility>
#include <vector>

#include "io/run_result.hpp"
#include "util/csv_table.hpp"

namespace crater {

using NamedTables = std::vector<std::pair<std::string, CsvTable>>;

void writeRunOutputs(const std::string& dir, const RunResult& result, const NamedTables& tables);

}  // namespace crater
