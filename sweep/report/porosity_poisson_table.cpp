// `sweep report --table porosity-poisson`: the crater per sand, porosity and Poisson ratio, each
// cell's replicates pooled (mean ± se), and which neighbouring cells of a series differ at 2
// sigma. A series is the cells that share the sand and one of the two parameters; neighbours
// are consecutive values of the other.
#include <algorithm>
#include <map>
#include <tuple>

#include "report/ensemble.hpp"
#include "report/report_tables.hpp"

namespace crater::sweep {

namespace {

struct Cell {
  std::string material;
  double porosity = 0.0, poisson = 0.0;
  GroupStats stats;
  size_t members = 0;
};

/// The rows of one series: `fixed` is the parameter held (porosity or Poisson), sorted by the
/// other, each row's differences against the one before it.
void addSeries(Table& t, const std::string& series, std::vector<const Cell*> cells, bool vary_porosity) {
  std::stable_sort(cells.begin(), cells.end(), [&](const Cell* a, const Cell* b) {
    return vary_porosity ? a->porosity < b->porosity : a->poisson < b->poisson;
  });
  for (size_t i = 0; i < cells.size(); ++i) {
    const Cell& c = *cells[i];
    const Cell* prev = i > 0 ? cells[i - 1] : nullptr;
    auto diff = [&](Spread GroupStats::*m) { return prev ? difference(prev->stats.*m, c.stats.*m) : ""; };
    const std::string members = std::to_string(c.members) + (c.stats.suspect ? " (" + std::to_string(c.stats.suspect) + " suspect, left out)" : "");
    t.rows.push_back({c.material, series, fmt(c.porosity), fmt(c.poisson), members,
                      meanSe(c.stats.R), diff(&GroupStats::R), meanSe(c.stats.d), diff(&GroupStats::d),
                      meanSe(c.stats.R_app), diff(&GroupStats::R_app), meanSe(c.stats.t_end_ms, "%.0f")});
  }
}

}  // namespace

Table porosityPoissonTable(const std::vector<PointData>& pts, const std::string&) {
  Table t;
  t.header = {"material", "series", "porosity", "poisson", "members", "R_rim_cm", "R_rim_vs_previous", "d_c_cm",
              "d_c_vs_previous", "R_app_cm", "R_app_vs_previous", "t_end_ms"};
  std::vector<Cell> cells;
  for (const auto& g : ensembleGroups(pts)) {
    const PointData& p = *g.members.front();
    Cell c;
    c.material = materialOf(p);
    c.porosity = p.scene["target"]["porosity"].get<double>();
    c.poisson = p.scene["target"]["poisson"].get<double>();
    c.stats = statsOf(g);
    c.members = g.members.size();
    cells.push_back(std::move(c));
  }
  // Series: the cells of one sand at one Poisson ratio (porosity varies), then at one porosity.
  for (bool vary_porosity : {true, false}) {
    std::map<std::tuple<std::string, double>, std::vector<const Cell*>> series;
    for (const Cell& c : cells) series[{c.material, vary_porosity ? c.poisson : c.porosity}].push_back(&c);
    for (const auto& [key, members] : series) {
      if (members.size() < 2) continue;
      const std::string name = vary_porosity ? "porosity at poisson " + fmt(std::get<1>(key))
                                             : "poisson at porosity " + fmt(std::get<1>(key));
      addSeries(t, name, members, vary_porosity);
    }
  }
  // A study of single cells (no series) still lists them.
  if (t.rows.empty())
    for (const Cell& c : cells) addSeries(t, "", {&c}, true);
  return t;
}

}  // namespace crater::sweep
