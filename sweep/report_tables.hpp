#pragma once
/// @file report_tables.hpp
/// @brief Read-only views of a study's database: `sweep status`, `sweep results`, `sweep query`.
#include <string>
#include <vector>

namespace crater::sweep {

struct ViewOptions {
  std::string workdir;
  std::vector<std::string> overrides;
  std::string format = "table";  ///< table | csv | json
};

/// A plain table: a header and rows of cells, printed as aligned text, CSV or JSON.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string render(const std::string& format) const;
};

int showStatus(const std::string& study_file, const ViewOptions& o);
int showResults(const std::string& study_file, const ViewOptions& o);
int runQuery(const std::string& study_file, const std::string& sql, const ViewOptions& o);

}  // namespace crater::sweep
