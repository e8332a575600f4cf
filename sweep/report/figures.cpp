#include "report/figures.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/atomic_file.hpp"
#include "materials/material_library.hpp"
#include "power_law_fit.hpp"
#include "report/ensemble.hpp"
#include "report/report_tables.hpp"
#include "util/config_reader.hpp"

namespace crater::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json scalingFigure(const std::vector<PointData>& pts, const std::string&) {
  json mats = json::array();
  for (const auto& [mat, s] : piSeries(pts)) {
    json m = {{"material", mat}, {"pi_2", s.pi2}, {"pi_R", s.piR}, {"a_experiment", s.experiment_a}};
    if (distinctSpeeds(s.v) >= 2) {
      const auto f = analysis::fitPowerLaw(s.pi2, s.piR);
      m["fit"] = {{"a", f.exponent}, {"log10_K", f.log10_coefficient}, {"se_a", f.se_exponent}};
    }
    mats.push_back(m);
  }
  return {{"materials", mats}};
}

json attenuationFigure(const std::vector<PointData>& pts, const std::string&) {
  json runs = json::array();
  for (const auto& p : pts) {
    const auto it = p.series.find("attenuation.P_over_P0");
    if (it == p.series.end()) continue;
    const AttenuationFit& f = p.result.diagnostics.attenuation.fit;
    runs.push_back({{"label", runLabel(p)}, {"l_over_rp", it->second.x}, {"P_over_P0", it->second.value},
                    {"alpha", f.fitted ? json(f.alpha) : json()}, {"B", f.fitted ? json(f.B) : json()}});
  }
  return {{"runs", runs}};
}

json peakPressureFigure(const std::vector<PointData>& pts, const std::string&) {
  json runs = json::array();
  for (const auto& p : pts) {
    if (!p.result.has_diagnostics) continue;
    const PeakPressureResult& pk = p.result.diagnostics.peak_pressure;
    json r = {{"label", runLabel(p)}, {"curve", pk.curve}};
    if (pk.fit.fitted) r["fit"] = {{"alpha", pk.fit.alpha}, {"B", pk.fit.B}, {"range", pk.fit_range}};
    runs.push_back(r);
  }
  return {{"runs", runs}};
}

json seismicFigure(const std::vector<PointData>& pts, const std::string&) {
  json runs = json::array();
  for (const auto& p : pts) {
    if (!p.result.has_diagnostics) continue;
    const PeakAccelerationResult& pk = p.result.diagnostics.peak_acceleration;
    json r = {{"label", runLabel(p)}, {"curve", pk.curve}, {"depth_m", pk.depth}, {"bandwidth_hz", pk.bandwidth}};
    if (pk.fitted) r["fit"] = {{"coefficient", pk.fit.coefficient()}, {"exponent", pk.fit.exponent}};
    if (pk.filtered_fitted)
      r["filtered_fit"] = {{"coefficient", pk.filtered_fit.coefficient()}, {"exponent", pk.filtered_fit.exponent}};
    runs.push_back(r);
  }
  return {{"runs", runs}};
}

json soundSpeedFigure(const std::vector<PointData>&, const std::string&) {
  // The granular law itself (docs/model.md 3), no run needed.
  const MaterialLibrary lib = MaterialLibrary::builtin();
  json mats = json::array();
  for (const std::string name : {"glass", "quartz"}) {
    const Material m = lib.resolve(name, 0.4, 0.25, "material");
    json P = json::array(), vp = json::array(), vs = json::array();
    for (double lp = 1.0; lp <= 8.0001; lp += 0.1) {
      const double pr = std::pow(10.0, lp);
      P.push_back(pr);
      vp.push_back(m.granular.vp(pr));
      vs.push_back(m.granular.vs(pr));
    }
    mats.push_back({{"material", name}, {"porosity", 0.4}, {"poisson", 0.25}, {"P_pa", P}, {"vp", vp}, {"vs", vs}});
  }
  return {{"materials", mats}};
}

json profileFigure(const std::vector<PointData>& pts, const std::string&) {
  json runs = json::array();
  for (const auto& p : pts) {
    const auto s = p.series.find("profile.z_surface_m"), i = p.series.find("profile.z_initial_m");
    if (s == p.series.end() || i == p.series.end()) continue;
    std::string label;  // the point's grid coordinates, "field=value, ..."
    for (const auto& [k, v] : p.coords.items())
      if (k != "replicate_of") label += (label.empty() ? "" : ", ") + k + "=" + v.dump();
    runs.push_back({{"label", label}, {"r_m", s->second.x}, {"z_surface_m", s->second.value},
                    {"z_initial_m", i->second.value}, {"R_rim_m", p.result.crater.rim_radius}});
  }
  return {{"runs", runs}};
}

json ensembleFigure(const std::vector<PointData>& pts, const std::string&) {
  json groups = json::array();
  for (const auto& g : ensembleGroups(pts)) {
    const GroupStats st = statsOf(g);
    json gj = {{"label", g.label}, {"geometry", geometryOf(*g.members.front())}, {"R_rim_cm", st.R_cm}};
    if (std::isfinite(st.R.mean)) gj["mean"] = st.R.mean;
    if (std::isfinite(st.R.sd)) gj["sd"] = st.R.sd, gj["se"] = st.R.se;
    groups.push_back(gj);
  }
  return {{"groups", groups}};
}

json tradeoffFigure(const std::vector<PointData>& pts, const std::string& axis) {
  const Table t = convergenceTable(pts, axis);
  json rows = json::array();
  for (const auto& r : t.rows) rows.push_back(r);
  return {{"axis", t.header[0]}, {"columns", t.header}, {"rows", rows}};
}

std::string plotScript() {
  if (const char* env = std::getenv("CRATERLAB_PLOT_SCRIPT")) return env;
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    self[n] = '\0';
    const fs::path dir = fs::path(self).parent_path();
    for (const fs::path& p : {dir / "plot_study.py", dir / ".." / ".." / "analysis" / "plot_study.py",
                              dir / ".." / "share" / "craterlab" / "plot_study.py"})
      if (fs::exists(p)) return fs::canonical(p).string();
  }
  return CRATERLAB_ANALYSIS_DIR "/plot_study.py";
}

}  // namespace

const std::vector<FigureKind>& figures() {
  static const std::vector<FigureKind> k = {
      {"scaling", "pi_R against pi_2 per material, the fit and the experimental slope", scalingFigure},
      {"attenuation", "P/P_0 against l/r_p when the shock reaches the container, with its fit", attenuationFigure},
      {"peak-pressure", "the peak-pressure envelope against l/r_p, with its fit", peakPressureFigure},
      {"seismic", "peak vertical acceleration 0.5 cm deep against distance / R_rim, raw and as an accelerometer of "
                  "the scene's bandwidth records it", seismicFigure},
      {"sound-speed", "V_p and V_s of the granular law against pressure", soundSpeedFigure},
      {"profile", "the final surface profiles above the pre-impact level", profileFigure},
      {"tradeoff", "R_rim change against wall time over the swept resolution or target", tradeoffFigure},
      {"ensemble", "each point's replicate members with their mean, sd and se", ensembleFigure}};
  return k;
}

std::vector<std::string> figureNames() {
  std::vector<std::string> n;
  for (const auto& k : figures()) n.push_back(k.name);
  return n;
}

json figureData(const std::string& name, const std::vector<PointData>& pts, const std::string& axis) {
  for (const auto& k : figures())
    if (name == k.name) {
      json d = k.data(pts, axis);
      d["figure"] = name;
      return d;
    }
  std::string list;
  for (const auto& n : figureNames()) list += (list.empty() ? "" : ", ") + n;
  throw SceneError("--figure " + name + ": expected one of " + list);
}

int drawFigure(const json& data, const std::string& out, const std::string& format) {
  const std::string tmp = out + ".data.json";
  writeFileAtomic(tmp, data.dump());
  // Debian's matplotlib lives with /usr/bin/python3 (a pyenv python3 may come first on PATH).
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string script = plotScript();
  const pid_t pid = fork();
  if (pid == 0) {
    execl(py.c_str(), py.c_str(), script.c_str(), tmp.c_str(), out.c_str(), format.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  fs::remove(tmp);
  const int rc = WIFEXITED(st) ? WEXITSTATUS(st) : 1;
  if (rc != 0) std::fprintf(stderr, "sweep: plotting %s failed (exit %d; needs python3-matplotlib)\n", out.c_str(), rc);
  return rc;
}

}  // namespace crater::sweep
