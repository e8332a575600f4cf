// Behaviour: `sweep report STUDY --html` as a person sees it, rendered in headless Chromium
// (Debian's chromium, installed by scripts/setup.sh --with-browser): the quick study's page has
// its runs table with one row per point and figures whose images decode to a non-zero size, with
// no console error; a point made to fail shows its reason; the velocity study's page carries
// the published runs, the porosity-Poisson page its cells' mean ± se, a study at three h its extrapolation.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "report/html_report.hpp"
#include "sweep_test_support.hpp"

using namespace crater::sweep;
using namespace crater::testutil;
using nlohmann::json;

namespace {

constexpr const char* kChromium = "/usr/bin/chromium";

/// The page's DOM after its scripts ran, as Chromium dumps it; `console` gets what the page
/// logged to the console (Chromium's log lines that carry CONSOLE).
std::string renderedDom(const fs::path& page, std::string& console) {
  const fs::path dir = page.parent_path(), profile = dir / "chromium_profile", err = dir / "chromium.err";
  // The flags of a closed network: no background connections, no first-run work, a fresh profile.
  const std::string cmd = std::string(kChromium) +
                          " --headless --no-sandbox --disable-gpu --disable-quic --no-first-run"
                          " --disable-background-networking --disable-component-update --disable-sync"
                          " --enable-logging=stderr --v=0 --virtual-time-budget=10000 --user-data-dir=" +
                          profile.string() + " --dump-dom file://" + fs::absolute(page).string() + " 2>" + err.string();
  FILE* p = popen(cmd.c_str(), "r");
  std::string dom;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) dom.append(buf, n);
  pclose(p);
  std::ifstream e(err);
  std::string line;
  console.clear();
  while (std::getline(e, line))
    if (line.find("CONSOLE") != std::string::npos) console += line + "\n";
  return dom;
}

/// The rows of the table with this id in a page.
size_t tableRows(const std::string& html, const std::string& id) {
  const size_t at = html.find("<table id=\"" + id + "\"");
  if (at == std::string::npos) return 0;
  const size_t body = html.find("<tbody>", at), end = html.find("</tbody>", at);
  size_t rows = 0;
  for (size_t k = html.find("<tr>", body); k != std::string::npos && k < end; k = html.find("<tr>", k + 1)) ++rows;
  return rows;
}

}  // namespace

TEST(HtmlReport, TheQuickStudysPageRendersItsRunsAndFiguresInChromium) {
  ASSERT_TRUE(fs::exists(kChromium)) << "Debian's chromium is needed: scripts/setup.sh --with-browser";
  const fs::path d = scratchDir("html_quick");
  const std::string sweep = std::string(SWEEP_BIN), study = std::string(CRATERLAB_SOURCE_DIR) + "/studies/quick.json",
                    work = " --workdir " + (d / "w").string();
  const auto run = runCommand(sweep + " run " + study + work + " --quiet --jobs 2 --threads 1");
  ASSERT_EQ(run.status, 0) << run.output;
  const auto rep = runCommand(sweep + " report " + study + work + " --html --out " + (d / "page" / "quick.html").string());
  ASSERT_EQ(rep.status, 0) << rep.output;
  std::string console;
  const std::string dom = renderedDom(d / "page" / "quick.html", console);
  const auto points = runCommand(sweep + " expand " + study);
  const size_t n = size_t(std::count(points.output.begin(), points.output.end(), '\n')) - 1;  // less the header
  EXPECT_EQ(tableRows(dom, "table-runs"), n) << dom.substr(0, 2000);
  EXPECT_EQ(tableRows(dom, "status"), n);
  // Every figure decoded to a non-zero size (the page's own marks, set once each image decoded).
  const std::regex decoded("data-decoded=\"([0-9]+)x([0-9]+)\"");
  int figures = 0;
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), decoded); it != std::sregex_iterator(); ++it)
    if (std::stoi((*it)[1]) > 0 && std::stoi((*it)[2]) > 0) ++figures;
  EXPECT_GE(figures, 3) << "figures decoded";
  EXPECT_EQ(dom.find("data-decoded=\"failed\""), std::string::npos);
  EXPECT_EQ(console, "") << "the page logged to the console";
  // The links to each point's files are relative: the page and the work folder move together.
  EXPECT_NE(dom.find("href=\"../w/points/"), std::string::npos);
  fs::remove_all(d);
}

TEST(HtmlReport, AFailedPointShowsItsReasonOnThePage) {
  ASSERT_TRUE(fs::exists(kChromium)) << "Debian's chromium is needed: scripts/setup.sh --with-browser";
  // Two unstruck 3 cm targets; an engine that fails, with a reason, for the one at porosity 0.35.
  const fs::path d = scratchDir("html_failed");
  writeFile(d / "s.json", R"({ "name": "fails", "max_attempts": 1, "base": { "geometry": "3d", "projectile": null,
      "gravity": 0.0, "target": { "shape": "hemisphere", "radius": 0.03, "shell": 0.005, "material": "quartz",
                  "porosity": 0.4, "poisson": 0.25 },
      "resolution": { "h": 0.005 }, "run": { "end_time": 1e-5 } },
    "grid": { "target.porosity": [0.35, 0.4] } })");
  writeFile(d / "engine.sh", "#!/bin/sh\nif grep -Eq '\"porosity\": ?0.35' \"$2\"; then echo 'made to fail: porosity 0.35' >&2; exit 4; fi\n"
                             "exec " + std::string(CRATER_BIN) + " \"$@\"\n");
  fs::permissions(d / "engine.sh", fs::perms::owner_all);
  const std::string sweep = std::string(SWEEP_BIN), study = (d / "s.json").string(), work = " --workdir " + (d / "w").string();
  runCommand(sweep + " run " + study + work + " --quiet --jobs 1 --threads 1 --engine " + (d / "engine.sh").string());
  const auto rep = runCommand(sweep + " report " + study + work + " --html");
  ASSERT_EQ(rep.status, 0) << rep.output;
  std::string console;
  const std::string dom = renderedDom(d / "w" / "report.html", console);
  EXPECT_EQ(tableRows(dom, "status"), 2u);
  EXPECT_NE(dom.find("<td>failed</td>"), std::string::npos) << dom.substr(0, 3000);
  EXPECT_NE(dom.find("made to fail: porosity 0.35"), std::string::npos) << dom.substr(0, 3000);
  EXPECT_EQ(tableRows(dom, "table-runs"), 1u);
  fs::remove_all(d);
}

namespace {
PointData impact(const std::string& id, const std::string& sand, double speed, double porosity, double R_cm, int k) {
  PointData p;
  p.id = id;
  p.coords = {{"target.porosity", porosity}, {"replicate", k}, {"replicate_of", sand + std::to_string(porosity)}};
  p.scene = {{"geometry", "rz"},
             {"resolution", {{"h", 0.00258}}},
             {"target", {{"material", sand}, {"porosity", porosity}, {"poisson", 0.25}}},
             {"projectile", {{"speed", speed}}}};
  p.result = crater::RunResult::fromJson({{"crater", {{"rim_radius_m", R_cm / 100}, {"depth_m", 0.03}, {"rim_found", true}}},
                                          {"run", {{"t_end_s", 0.1}, {"wall_s", 100.0}, {"host", "m1"}}},
                                          {"engine", {{"commit", "abc"}}}});
  return p;
}
}  // namespace

TEST(HtmlReport, ThePageHoldsTheTablesThatApplyToItsStudy) {
  HtmlReportInput in;
  in.figures = false;
  in.spec.name = "porosity";
  Block b;
  b.grid.push_back({"target.porosity", {0.3, 0.4}});
  b.has_replicates = true;
  b.replicates.count = 2;
  in.spec.blocks = {b};
  for (double phi : {0.3, 0.4})
    for (int k = 0; k < 2; ++k) {
      in.done.push_back(impact("p" + std::to_string(phi) + std::to_string(k), "quartz", 100, phi, 5.0 + phi + 0.1 * k, k));
      in.states.push_back({in.done.back().id, crater::db::PointStatus::Done, "", in.done.back().coords.dump(), "", 0, 0});
    }
  const std::string page = htmlReport(in);
  const auto tables = applicableTables(in);
  EXPECT_NE(std::find(tables.begin(), tables.end(), "porosity-poisson"), tables.end());
  EXPECT_NE(std::find(tables.begin(), tables.end(), "ensemble"), tables.end());
  // The cells' mean ± se (5.35 ± 0.05 at porosity 0.3) and the published run of this sand and
  // speed (run 5: quartz, 100 m/s, R_rim 4.7 cm) beside ours.
  EXPECT_NE(page.find("5.350 ± 0.050"), std::string::npos);
  EXPECT_NE(page.find("id=\"table-published\""), std::string::npos);
  EXPECT_NE(page.find("<td>4.7</td>"), std::string::npos);
  EXPECT_EQ(tableRows(page, "table-porosity-poisson"), 2u);
}

TEST(HtmlReport, AStudyOfThreeResolutionsShowsItsExtrapolationAndTheFinestRunsError) {
  // d_c = 4.5 - 3 h (cm) at h = 0.258 / 0.194 / 0.129 cm, set by blocks (no h axis), 2 members
  // each: the page carries one extrapolation row per measure, the order 1 and d_c at h -> 0.
  HtmlReportInput in;
  in.figures = false;
  in.spec.name = "resolution";
  Block b;
  b.has_replicates = true;
  b.replicates.count = 2;
  in.spec.blocks = {b};
  for (double h : {0.00258, 0.00194, 0.00129})
    for (int k = 0; k < 2; ++k) {
      PointData p = impact("h" + std::to_string(h) + std::to_string(k), "quartz", 100, 0.4, 5.0, k);
      p.coords = {{"resolution.h", h}, {"replicate", k}, {"replicate_of", "h" + std::to_string(h)}};
      p.scene["resolution"]["h"] = h;
      p.result.crater.depth = (4.5 - 300 * h + (k ? 1e-4 : -1e-4)) / 100;
      in.done.push_back(p);
      in.states.push_back({p.id, crater::db::PointStatus::Done, "", p.coords.dump(), "", 0, 0});
    }
  const auto tables = applicableTables(in);
  EXPECT_NE(std::find(tables.begin(), tables.end(), "extrapolation"), tables.end());
  const std::string page = htmlReport(in);
  EXPECT_EQ(tableRows(page, "table-extrapolation"), 3u);  // R_rim, d_c, R_app
  EXPECT_NE(page.find("<td>4.500</td>"), std::string::npos) << page.substr(page.find("table-extrapolation"), 3000);
  // A study at one h has no such table.
  in.done.resize(2);
  const auto one = applicableTables(in);
  EXPECT_EQ(std::find(one.begin(), one.end(), "extrapolation"), one.end());
}
