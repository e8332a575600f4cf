#pragma once
/// @file csv_table.hpp
/// @brief A table of numbers with named columns, as the engine's CSV outputs hold them
/// (energy.csv, profile.csv, probes.csv, ...). The recorders fill tables; io writes them.
#include <sstream>
#include <string>
#include <vector>

namespace crater {

struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int precision = 9;  ///< significant digits (the stream's default float format)

  /// The header line, then one line per row.
  std::string text() const {
    std::ostringstream o;
    o.precision(precision);
    for (size_t k = 0; k < columns.size(); ++k) o << (k ? "," : "") << columns[k];
    o << '\n';
    for (const auto& r : rows) {
      for (size_t k = 0; k < r.size(); ++k) {
        if (k) o << ',';
        o << r[k];
      }
      o << '\n';
    }
    return o.str();
  }
};

}  // namespace crater
