#pragma once
/// @file table.hpp
/// @brief A plain table of text cells, printed as aligned text, CSV, Markdown, LaTeX or JSON.
#include <string>
#include <vector>

namespace crater::sweep {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  /// `format`: table | csv | md | tex | json.
  std::string render(const std::string& format) const;
};

/// The formats render() knows, for the CLI's checks.
const std::vector<std::string>& tableFormats();

}  // namespace crater::sweep
