#include "report/html_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "io/atomic_file.hpp"
#include "report/ensemble.hpp"
#include "report/figures.hpp"
#include "report/report_tables.hpp"

namespace crater::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (unsigned(uint8_t(in[i])) << 16) | (unsigned(uint8_t(in[i + 1])) << 8) | uint8_t(in[i + 2]);
    for (int s = 18; s >= 0; s -= 6) out += k[(v >> s) & 63];
  }
  if (i < in.size()) {
    const unsigned v = (unsigned(uint8_t(in[i])) << 16) | (i + 1 < in.size() ? unsigned(uint8_t(in[i + 1])) << 8 : 0u);
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < in.size() ? k[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

std::string tableHtml(const Table& t, const std::string& id) {
  std::string o = "<table id=\"" + id + "\"><thead><tr>";
  for (const auto& h : t.header) o += "<th>" + esc(h) + "</th>";
  o += "</tr></thead><tbody>\n";
  for (const auto& r : t.rows) {
    o += "<tr>";
    for (const auto& c : r) o += "<td>" + esc(c) + "</td>";
    o += "</tr>\n";
  }
  return o + "</tbody></table>\n";
}

std::string valueText(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string coordsText(const json& c) {
  std::string s;
  for (auto it = c.begin(); it != c.end(); ++it) {
    if (it.key() == "replicate_of") continue;
    s += (s.empty() ? "" : ", ") + it.key() + " = " + valueText(it.value());
  }
  return s.empty() ? "(the base scene)" : s;
}

bool sweeps(const StudySpec& s, const std::string& field) {
  const auto f = s.axisFields();
  return std::find(f.begin(), f.end(), field) != f.end();
}

bool hasImpacts(const HtmlReportInput& in) {
  return std::any_of(in.done.begin(), in.done.end(), [](const PointData& p) { return !p.scene["projectile"].is_null(); });
}

bool scalingApplies(const HtmlReportInput& in) {
  std::map<std::string, std::vector<double>> speeds;
  for (const auto& p : in.done)
    if (!p.scene["projectile"].is_null()) speeds[materialOf(p)].push_back(speedOf(p));
  return std::any_of(speeds.begin(), speeds.end(), [](const auto& m) { return distinctSpeeds(m.second) >= 2; });
}

/// The caption of a table or figure: its registry's help.
template <class Registry>
std::string helpOf(const Registry& r, const std::string& name) {
  for (const auto& k : r)
    if (name == k.name) return k.help;
  return "";
}

/// One figure drawn as SVG into a data URI, or a note where it could not be drawn.
std::string figureHtml(const std::string& name, const HtmlReportInput& in) {
  const std::string caption = esc(name + ": " + helpOf(figures(), name));
  if (!in.figures) return "<figure><figcaption>" + caption + " (not drawn)</figcaption></figure>\n";
  const fs::path tmp = fs::temp_directory_path() / ("craterlab_figure_" + std::to_string(::getpid()) + "_" + name + ".svg");
  const int rc = drawFigure(figureData(name, in.done), tmp.string(), "svg");
  std::ifstream f(tmp, std::ios::binary);
  std::stringstream svg;
  svg << f.rdbuf();
  fs::remove(tmp);
  if (rc != 0 || svg.str().empty())
    return "<figure><figcaption>" + caption + " (could not be drawn: needs python3-matplotlib)</figcaption></figure>\n";
  return "<figure><img alt=\"" + esc(name) + "\" src=\"data:image/svg+xml;base64," + base64(svg.str()) +
         "\"><figcaption>" + caption + "</figcaption></figure>\n";
}

std::string header(const HtmlReportInput& in) {
  const StudySpec& s = in.spec;
  std::string o = "<h1>" + esc(s.name) + "</h1>\n<p>" + esc(s.description) + "</p>\n<dl>\n";
  const json& base = s.source.contains("base") ? s.source["base"] : json();
  o += "<dt>base scene</dt><dd>" + esc(base.is_string() ? base.get<std::string>() : std::string("(inline)")) + "</dd>\n";
  if (!s.variant().empty()) o += "<dt>overrides</dt><dd>" + esc(s.variant()) + "</dd>\n";
  std::string axes;
  for (const auto& b : s.blocks)
    for (const auto* list : {&b.grid, &b.zip})
      for (const auto& a : *list) {
        std::string v;
        for (const auto& x : a.values) v += (v.empty() ? "" : ", ") + valueText(x);
        axes += "<li>" + esc(a.field + ": " + v) + "</li>";
      }
  o += "<dt>axes</dt><dd><ul>" + (axes.empty() ? std::string("<li>none</li>") : axes) + "</ul></dd>\n";
  std::set<std::string> commits, hosts;
  double wall = 0.0, cpu = 0.0;
  for (const auto& p : in.done) {
    commits.insert(p.result.engine_commit.empty() ? "unknown" : p.result.engine_commit);
    hosts.insert(p.result.run.host.empty() ? "unknown" : p.result.run.host);
    if (std::isfinite(p.result.run.wall_s)) {
      wall += p.result.run.wall_s;
      cpu += p.result.run.wall_s * std::max(1, p.result.run.threads);
    }
  }
  auto joined = [](const std::set<std::string>& v) {
    std::string o;
    for (const auto& x : v) o += (o.empty() ? "" : ", ") + x;
    return o.empty() ? std::string("none yet") : o;
  };
  o += "<dt>engine commit</dt><dd>" + esc(joined(commits)) + "</dd>\n";
  o += "<dt>machines</dt><dd>" + esc(joined(hosts)) + "</dd>\n";
  o += "<dt>cost</dt><dd>" + esc(fmt(wall, "%.0f") + " s of run wall time over " + std::to_string(in.done.size()) +
                                 " finished runs (" + fmt(cpu / 3600.0, "%.2f") + " core-hours)") +
       "</dd>\n</dl>\n";
  return o;
}

std::string statusSection(const HtmlReportInput& in) {
  std::map<std::string, const PointData*> done;
  for (const auto& p : in.done) done[p.id] = &p;
  Table t;
  t.header = {"point", "coordinates", "status", "reason"};
  std::map<std::string, int> count;
  for (const auto& s : in.states) {
    std::string status = db::toString(s.status), reason;
    if (s.status == db::PointStatus::Done && done.count(s.id) && done[s.id]->result.run.suspect) {
      status = "suspect";
      for (const auto& w : done[s.id]->result.run.warnings) reason += (reason.empty() ? "" : "; ") + w;
    } else if (s.status == db::PointStatus::Failed) {
      reason = s.last_error;
    } else if (s.status != db::PointStatus::Done) {
      status = "not run (" + status + ")";
    }
    ++count[status];
    t.rows.push_back({s.id, coordsText(json::parse(s.coords_json)), status, reason});
  }
  std::string summary;
  for (const auto& [k, n] : count) summary += (summary.empty() ? "" : ", ") + std::to_string(n) + " " + k;
  return "<h2>Points</h2>\n<p>" + esc(std::to_string(in.states.size()) + " points: " + summary) + "</p>\n" +
         tableHtml(t, "status");
}

std::string pointsSection(const HtmlReportInput& in) {
  std::string o = "<h2>Each point</h2>\n<table id=\"points\"><thead><tr><th>point</th><th>parameters</th><th>files</th>"
                  "</tr></thead><tbody>\n";
  for (const auto& p : in.done) {
    const json& sc = p.scene;
    std::string params = coordsText(p.coords) + "; " + geometryOf(p) + ", h = " +
                         fmt(100 * sc["resolution"]["h"].get<double>()) + " cm, " + materialOf(p) + " porosity " +
                         fmt(sc["target"]["porosity"].get<double>()) + ", Poisson " +
                         fmt(sc["target"]["poisson"].get<double>());
    if (!sc["projectile"].is_null()) params += ", " + fmt(speedOf(p)) + " m/s";
    std::string links;
    for (const char* f : {"result.json", "scene.json", "profile.csv", "crater_history.csv", "profile_history.csv",
                          "energy.csv", "probes.csv", "peak_acceleration.csv", "engine.log"})
      links += "<a href=\"" + esc(in.points_href + "/" + p.id + "/" + f) + "\">" + f + "</a> ";
    o += "<tr><td>" + esc(p.id) + "</td><td>" + esc(params) + "</td><td>" + links + "</td></tr>\n";
  }
  return o + "</tbody></table>\n";
}

const char* const kStyle =
    "body{font-family:sans-serif;max-width:84rem;margin:1rem auto;padding:0 1rem;color:#222}"
    "table{border-collapse:collapse;margin:0.5rem 0 1.5rem;font-size:0.8rem;display:block;overflow-x:auto}"
    "th,td{border:1px solid #ccc;padding:0.2rem 0.4rem;text-align:left;white-space:nowrap}"
    "th{background:#eee}tbody tr:nth-child(even){background:#f7f7f7}"
    "figure{display:inline-block;margin:0.5rem;max-width:40rem}figure img{max-width:100%}"
    "figcaption{font-size:0.8rem;color:#555}dt{font-weight:bold}dd{margin:0 0 0.4rem 1rem}";

}  // namespace

std::vector<std::string> applicableTables(const HtmlReportInput& in) {
  std::vector<std::string> t = {"runs"};
  if (in.spec.hasReplicates()) t.push_back("ensemble");
  if (sweeps(in.spec, "target.porosity") || sweeps(in.spec, "target.poisson")) t.push_back("porosity-poisson");
  if (sweeps(in.spec, "resolution.h") || sweeps(in.spec, "target.radius")) t.push_back("convergence");
  // Wherever a scheme ran at three resolutions (an h axis, or blocks that set h), its numerical
  // error: the Richardson extrapolation and the finest run's GCI.
  if (!in.done.empty() && !extrapolationTable(in.done, "").rows.empty()) t.push_back("extrapolation");
  if (scalingApplies(in)) t.push_back("scaling");
  if (std::any_of(in.done.begin(), in.done.end(), [](const PointData& p) { return p.result.has_collapse; }))
    t.push_back("collapse");
  if (!in.done.empty() && !publishedTable(in.done, "").rows.empty()) t.push_back("published");
  return t;
}

std::vector<std::string> applicableFigures(const HtmlReportInput& in) {
  std::vector<std::string> f;
  if (hasImpacts(in)) f = {"profile", "seismic", "attenuation", "peak-pressure"};
  if (scalingApplies(in)) f.push_back("scaling");
  if (in.spec.hasReplicates()) f.push_back("ensemble");
  if (sweeps(in.spec, "resolution.h") || sweeps(in.spec, "target.radius")) f.push_back("tradeoff");
  if (!in.done.empty()) f.push_back("sound-speed");
  return f;
}

std::string htmlReport(const HtmlReportInput& in) {
  std::string o = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + esc(in.spec.name) +
                  " - craterlab study</title><style>" + kStyle + "</style></head><body>\n";
  o += header(in);
  o += statusSection(in);
  o += "<h2>Tables</h2>\n<p>Lengths in cm unless a column says otherwise; \"a ± b\" is the mean of a point's "
       "replicates and its standard error; \"*\" marks a difference resolved at 2 sigma.</p>\n";
  for (const auto& name : applicableTables(in))
    o += "<h3>" + esc(name) + "</h3>\n<p>" + esc(helpOf(reportTables(), name)) + "</p>\n" +
         tableHtml(reportTable(name, in.done), "table-" + name);
  o += "<h2>Figures</h2>\n";
  for (const auto& name : applicableFigures(in)) o += figureHtml(name, in);
  o += pointsSection(in);
  // Marks each figure once its image has decoded (tests/test_html_report.cpp reads the marks).
  o += "<script>for (const i of document.images) i.decode().then(() => { i.dataset.decoded = i.naturalWidth + 'x' + "
       "i.naturalHeight; }, () => { i.dataset.decoded = 'failed'; });</script>\n</body></html>\n";
  return o;
}

std::string writeHtmlReport(const std::string& study_file, const ViewOptions& o, const std::string& out) {
  HtmlReportInput in;
  const OpenedStudy s = openStudy(study_file, o);
  in.spec = s.spec;
  in.states = db::StudyStore(*s.db).points(s.study);
  in.done = loadPoints(study_file, o);
  const fs::path page = out.empty() ? fs::path(s.wd->root()) / "report.html" : fs::path(out);
  const fs::path dir = fs::absolute(page).parent_path();
  fs::create_directories(dir);
  in.points_href = fs::relative(fs::absolute(fs::path(s.wd->root()) / "points"), dir).generic_string();
  writeFileAtomic(page.string(), htmlReport(in));
  return page.string();
}

}  // namespace crater::sweep
