#include "report/table.hpp"

#include <cstdlib>
#include <nlohmann/json.hpp>

namespace crater::sweep {

namespace {

std::string csv(const Table& t) {
  auto cell = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return q + "\"";
  };
  auto line = [&](const std::vector<std::string>& r) {
    std::string l;
    for (size_t k = 0; k < r.size(); ++k) l += (k ? "," : "") + cell(r[k]);
    return l + "\n";
  };
  std::string out = line(t.header);
  for (const auto& r : t.rows) out += line(r);
  return out;
}

std::string markdown(const Table& t) {
  auto row = [](const std::vector<std::string>& r) {
    std::string l = "|";
    for (const auto& c : r) l += " " + c + " |";
    return l + "\n";
  };
  std::string out = row(t.header) + "|";
  for (size_t k = 0; k < t.header.size(); ++k) out += "---|";
  out += "\n";
  for (const auto& r : t.rows) out += row(r);
  return out;
}

std::string latex(const Table& t) {
  auto esc = [](const std::string& c) {
    std::string e;
    for (char ch : c) e += (ch == '_' || ch == '%' || ch == '&' || ch == '#') ? std::string("\\") + ch : std::string(1, ch);
    return e;
  };
  auto line = [&](const std::vector<std::string>& r) {
    std::string l;
    for (size_t k = 0; k < r.size(); ++k) l += (k ? " & " : "") + esc(r[k]);
    return l + " \\\\\n";
  };
  std::string out = "\\begin{tabular}{" + std::string(t.header.size(), 'l') + "}\n\\hline\n" + line(t.header) + "\\hline\n";
  for (const auto& r : t.rows) out += line(r);
  return out + "\\hline\n\\end{tabular}\n";
}

/// One object per row; a cell that reads as a number becomes one, an empty cell null.
std::string jsonRows(const Table& t) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& r : t.rows) {
    nlohmann::json o = nlohmann::json::object();
    for (size_t k = 0; k < t.header.size() && k < r.size(); ++k) {
      const std::string& s = r[k];
      char* end = nullptr;
      const double v = std::strtod(s.c_str(), &end);
      if (!s.empty() && end && *end == '\0') o[t.header[k]] = v;
      else if (s.empty()) o[t.header[k]] = nullptr;
      else o[t.header[k]] = s;
    }
    a.push_back(o);
  }
  return a.dump(2) + "\n";
}

/// Columns padded to their widest cell, a rule under the header.
std::string aligned(const Table& t) {
  std::vector<size_t> w(t.header.size());
  for (size_t k = 0; k < t.header.size(); ++k) w[k] = t.header[k].size();
  for (const auto& r : t.rows)
    for (size_t k = 0; k < r.size() && k < w.size(); ++k) w[k] = std::max(w[k], r[k].size());
  auto line = [&](const std::vector<std::string>& r) {
    std::string l;
    for (size_t k = 0; k < w.size(); ++k) {
      const std::string s = k < r.size() ? r[k] : "";
      l += (k ? "  " : "") + s + std::string(w[k] - s.size(), ' ');
    }
    while (!l.empty() && l.back() == ' ') l.pop_back();
    return l + "\n";
  };
  std::vector<std::string> rule;
  for (size_t k = 0; k < w.size(); ++k) rule.push_back(std::string(w[k], '-'));
  std::string out = line(t.header) + line(rule);
  for (const auto& r : t.rows) out += line(r);
  return out;
}

}  // namespace

std::string Table::render(const std::string& format) const {
  if (format == "csv") return csv(*this);
  if (format == "md") return markdown(*this);
  if (format == "tex") return latex(*this);
  if (format == "json") return jsonRows(*this);
  return aligned(*this);
}

const std::vector<std::string>& tableFormats() {
  static const std::vector<std::string> f = {"table", "csv", "json", "md", "tex"};
  return f;
}

}  // namespace crater::sweep
