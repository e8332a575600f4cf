#include "study_report.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

#include "io/atomic_file.hpp"
#include "util/config_reader.hpp"
#include "util/json_path.hpp"
#include "database.hpp"
#include "materials/material_library.hpp"
#include "pi_scaling.hpp"
#include "study.hpp"
#include "study_store.hpp"
#include "workdir.hpp"

namespace crater::sweep {

namespace fs = std::filesystem;
using nlohmann::json;

const json& PointData::node(const std::string& name) const {
  static const json missing;
  const json* n = &result;
  size_t start = 0;
  while (start <= name.size()) {
    const size_t dot = name.find('.', start);
    const std::string part = name.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!n->is_object() || !n->contains(part)) return missing;
    n = &(*n)[part];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return *n;
}

double PointData::metric(const std::string& name, double fallback) const {
  const json& n = node(name);
  if (n.is_boolean()) return n.get<bool>() ? 1.0 : 0.0;
  return n.is_number() ? n.get<double>() : fallback;
}

double experimentalA(const std::string& material) {
  // Laboratory pi-scaling exponent on the same sand (MODEL.md 7), from the material library.
  try {
    const Material m = MaterialLibrary::builtin().resolve(material, 0.4, 0.25, "material");
    return m.crater_scaling.known ? m.crater_scaling.a : NAN;
  } catch (const SceneError&) {
    return NAN;
  }
}

std::vector<PointData> loadPoints(const std::string& study_file, const ViewOptions& o) {
  const StudySpec spec = loadStudy(study_file, o.overrides);
  const Workdir wd(o.workdir, study_file, spec.name);
  if (!fs::exists(wd.database())) throw SceneError(study_file + ": study " + spec.name + " has not been run (no " + wd.database() + ")");
  db::Database db(wd.database(), db::Database::Mode::ReadOnly);
  db::StudyStore store(db);
  const int64_t study = store.findStudy(spec.name, spec.variant());
  if (study < 0) throw SceneError(study_file + ": study " + spec.name + " has not been run in " + wd.root());
  auto q = db.prepare("SELECT result_json FROM results WHERE point_id = ?1");
  std::vector<PointData> out;
  for (const auto& p : store.points(study)) {
    if (p.status != "done") continue;
    q.bind(1, p.id);
    if (!q.step()) {
      q.reset();
      continue;
    }
    PointData d;
    d.id = p.id;
    d.status = p.status;
    d.coords = json::parse(p.coords_json);
    d.scene = json::parse(p.scene_json);
    d.result = json::parse(q.text(0));
    d.dir = wd.pointDir(p.id);
    q.reset();
    out.push_back(std::move(d));
  }
  return out;
}

namespace {

std::string fmt(double v, const char* f = "%.4g") {
  if (!std::isfinite(v)) return "";
  char b[48];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
std::string pm(double v, double e, const char* f = "%.3f") {
  if (!std::isfinite(v)) return "";
  return fmt(v, f) + " ± " + fmt(e, f);
}

std::string materialOf(const PointData& p) { return p.scene["target"]["material"].get<std::string>(); }

struct MaterialSeries {
  std::vector<double> pi2, piR, pi4, v, core, cs0;
  std::vector<double> piR_app;  ///< pi_R of the apparent radius (crater_profile.hpp); NaN where absent
  std::vector<bool> target_ok;  ///< target radius >= 1.5 R_rim (MODEL.md 8): the wall did not shrink it
  std::vector<std::string> ids;
};

/// Pi groups of every point, per target material (MODEL.md 7): rho_t is the target's reference
/// density at the point's porosity, m_p the simulated projectile mass, r_p the scene's radius.
/// "rz", "3d", or "3d/2" and "3d/4" for a half and a quarter through symmetry planes.
std::string geometryOf(const PointData& p) {
  const auto& sc = p.scene;
  if (sc.value("geometry", "3d") == "rz") return "rz";
  int planes = 0;
  if (sc.contains("symmetry"))
    for (const char* k : {"x", "y"}) planes += sc["symmetry"].value(k, false) ? 1 : 0;
  return planes == 0 ? "3d" : planes == 1 ? "3d/2" : "3d/4";
}

/// Legend text of one run: material, speed, geometry and h.
std::string runLabel(const PointData& p) {
  return materialOf(p) + " " + fmt(p.scene["projectile"]["speed"].get<double>()) + " m/s, " + geometryOf(p) +
         ", h " + fmt(100 * p.scene["resolution"]["h"].get<double>()) + " cm";
}

}  // namespace

// Old results: the quarter's mass inflated pi_R by 4^(1/3) for every "3d/4" run.
double projectileMass(const PointData& p) {
  const double m = p.metric("projectile.mass_kg");
  if (p.metric("projectile.modelled_fraction", 0.0) > 0.0) return m;
  const std::string g = geometryOf(p);
  return g == "3d/4" ? 4.0 * m : g == "3d/2" ? 2.0 * m : m;
}

namespace {

std::map<std::string, MaterialSeries> piSeries(const std::vector<PointData>& pts) {
  const MaterialLibrary lib = MaterialLibrary::builtin();
  std::map<std::string, MaterialSeries> out;
  for (const auto& p : pts) {
    const auto& sc = p.scene;
    if (sc["projectile"].is_null()) continue;
    const double R = p.metric("crater.rim_radius_m");
    if (!(R > 0) || p.metric("crater.rim_found", 0) == 0) continue;
    const Material t = lib.resolve(sc["target"]["material"].get<std::string>(), sc["target"]["porosity"].get<double>(),
                                   sc["target"]["poisson"].get<double>(), "target.material");
    const Material pr = lib.resolve(sc["projectile"]["material"].get<std::string>(), "projectile.material");
    const double v = sc["projectile"]["speed"].get<double>();
    const auto g = analysis::piGroups(R, t.referenceDensity(), projectileMass(p), sc["gravity"].get<double>(),
                                      sc["projectile"]["radius"].get<double>(), v, pr.referenceDensity());
    auto& s = out[materialOf(p)];
    s.pi2.push_back(g.pi_2);
    s.piR.push_back(g.pi_R);
    // pi_R scales as R (pi_R = R (rho_t / m_p)^(1/3)), so the apparent radius's is pi_R R_app / R.
    s.piR_app.push_back(p.metric("crater.apparent_found", 0) != 0 ? g.pi_R * p.metric("crater.apparent_radius_m") / R
                                                                  : NAN);
    s.pi4.push_back(g.pi_4);
    s.v.push_back(v);
    s.core.push_back(p.metric("diagnostics.core_pressure.peak_over_P0"));
    s.cs0.push_back(p.metric("diagnostics.core_pressure.c_s0_m_s"));
    const auto& tr = sc["target"].contains("radius") ? sc["target"]["radius"] : json();
    s.target_ok.push_back(!tr.is_number() || tr.get<double>() >= 1.5 * R);
    s.ids.push_back(p.id);
  }
  return out;
}

/// Mean, sample standard deviation, standard error of the mean, range (NaN where undefined).
struct Spread {
  double mean = NAN, sd = NAN, se = NAN, min = NAN, max = NAN;
};

Spread spread(const std::vector<double>& v) {
  Spread s;
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;  // in the study's order: the same table every time
  s.mean = sum / double(v.size());
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  if (v.size() < 2) return s;
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(ss / double(v.size() - 1));
  s.se = s.sd / std::sqrt(double(v.size()));
  return s;
}

/// A point and its replicate members: the runs of the same "replicate_of" (a point without
/// replicates is a group of one).
struct EnsembleGroup {
  std::string label;  ///< its swept "field=value, ...", or the run's label when nothing is swept
  std::vector<const PointData*> members;
};

std::vector<EnsembleGroup> ensembleGroups(const std::vector<PointData>& pts) {
  std::vector<EnsembleGroup> out;
  std::map<std::string, size_t> at;
  for (const auto& p : pts) {
    const std::string key = p.coords.value("replicate_of", p.id);
    if (!at.count(key)) {
      at[key] = out.size();
      EnsembleGroup g;
      for (const auto& [k, v] : p.coords.items())
        if (k != "replicate" && k != "replicate_of")
          g.label += (g.label.empty() ? "" : ", ") + k + "=" + (v.is_string() ? v.get<std::string>() : v.dump());
      if (g.label.empty()) g.label = runLabel(p);  // the point's fields are all in its block's set
      out.push_back(std::move(g));
    }
    out[at[key]].members.push_back(&p);
  }
  return out;
}

/// What the reports take from a group's members. The crater figures are over the members that
/// found a rim (a crater that fills the target has none; its "rim" is the highest point
/// anywhere); the run figures over all members.
struct GroupStats {
  std::vector<double> R_cm, d_cm;
  Spread R, d, steps, wall, t_end_ms;
  Spread R_app, V_app;  ///< the apparent crater (crater_profile.hpp), over the members that have one
  int found = 0;
  double energy_error_max = 0.0;
};

GroupStats statsOf(const EnsembleGroup& g) {
  GroupStats s;
  std::vector<double> steps, wall, t_end, R_app, V_app;
  for (const PointData* p : g.members) {
    if (p->metric("crater.apparent_found", 0) != 0) {
      R_app.push_back(100 * p->metric("crater.apparent_radius_m"));
      V_app.push_back(1e6 * p->metric("crater.apparent_volume_m3"));
    }
    if (p->metric("crater.rim_found", 0) != 0) {
      ++s.found;
      s.R_cm.push_back(100 * p->metric("crater.rim_radius_m"));
      s.d_cm.push_back(100 * p->metric("crater.depth_m"));
    }
    steps.push_back(p->metric("run.steps"));
    wall.push_back(p->metric("run.wall_s"));
    t_end.push_back(1e3 * p->metric("run.t_end_s"));
    s.energy_error_max = std::max(s.energy_error_max, std::abs(p->metric("run.energy_error", 0.0)));
  }
  s.R = spread(s.R_cm);
  s.d = spread(s.d_cm);
  s.steps = spread(steps);
  s.wall = spread(wall);
  s.t_end_ms = spread(t_end);
  s.R_app = spread(R_app);
  s.V_app = spread(V_app);
  return s;
}

/// Speeds that differ by more than 1e-6 of their size: the replicates of one point (study.hpp),
/// whose speeds differ by k x 1e-12 m/s, are one speed, and a fit needs two.
size_t distinctSpeeds(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  size_t n = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if (i == 0 || v[i] - v[i - 1] > 1e-6 * std::abs(v[i])) ++n;
  return n;
}

/// The convergence table of a study with replicates: one row per point, its members' mean rim
/// (over those that found one) with its standard error, and the mean cost of one run.
Table pooledConvergence(const std::string& ax, bool by_h, std::vector<EnsembleGroup> groups) {
  auto key = [&](const EnsembleGroup& g) {
    const json v = valueAt(g.members.front()->scene, ax);
    return v.is_number() ? v.get<double>() : NAN;
  };
  std::stable_sort(groups.begin(), groups.end(), [&](const auto& a, const auto& b) { return key(a) < key(b); });
  std::vector<GroupStats> rows;
  for (const auto& g : groups) rows.push_back(statsOf(g));
  Table t;
  t.header = {ax, "members", "R_rim_cm", "R_rim_se_cm", "change_vs_reference_pct", "d_c_cm", "particles", "steps",
              "wall_s", "reference"};
  const size_t ref = by_h ? 0 : groups.size() - 1;  // the finest h or the largest target
  for (size_t i = 0; i < groups.size(); ++i) {
    const double R = rows[i].R.mean, R0 = rows[ref].R.mean;
    t.rows.push_back({fmt(key(groups[i]), "%.5g"), std::to_string(groups[i].members.size()), fmt(R, "%.3f"),
                      fmt(rows[i].R.se, "%.3f"), fmt(100 * (R - R0) / R0, "%+.1f"), fmt(rows[i].d.mean, "%.3f"),
                      fmt(groups[i].members.front()->metric("run.particles"), "%.0f"), fmt(rows[i].steps.mean, "%.0f"),
                      fmt(rows[i].wall.mean, "%.1f"), i == ref ? "yes" : ""});
  }
  return t;
}

std::string convergenceAxis(const std::vector<PointData>& pts, const std::string& axis) {
  if (!axis.empty()) return axis;
  std::set<double> h, r;
  for (const auto& p : pts) {
    h.insert(p.scene["resolution"]["h"].get<double>());
    if (p.scene["target"].contains("radius") && p.scene["target"]["radius"].is_number())
      r.insert(p.scene["target"]["radius"].get<double>());
  }
  return r.size() > h.size() ? "target.radius" : "resolution.h";
}

}  // namespace

Table reportTable(const std::string& table, const std::vector<PointData>& pts, const std::string& axis) {
  Table t;
  if (table == "runs") {
    t.header = {"run", "geometry", "material", "v_imp_m_s", "R_rim_cm", "d_c_cm", "R_app_cm", "V_app_cm3", "alpha",
                "B", "alpha_peak", "core_P_over_P0", "particles", "wall_s"};
    for (const auto& p : pts) {
      const bool apparent = p.metric("crater.apparent_found", 0) != 0;  // absent in results before it
      t.rows.push_back({p.id.substr(0, 8), geometryOf(p), materialOf(p),
                        p.scene["projectile"].is_null() ? "" : fmt(p.scene["projectile"]["speed"].get<double>()),
                        fmt(100 * p.metric("crater.rim_radius_m"), "%.3f"), fmt(100 * p.metric("crater.depth_m"), "%.3f"),
                        apparent ? fmt(100 * p.metric("crater.apparent_radius_m"), "%.3f") : "",
                        apparent ? fmt(1e6 * p.metric("crater.apparent_volume_m3"), "%.2f") : "",
                        fmt(p.metric("diagnostics.attenuation.alpha"), "%.3f"), fmt(p.metric("diagnostics.attenuation.B"), "%.3f"),
                        fmt(p.metric("diagnostics.peak_pressure.alpha"), "%.3f"),
                        fmt(p.metric("diagnostics.core_pressure.peak_over_P0"), "%.4g"), fmt(p.metric("run.particles"), "%.0f"),
                        fmt(p.metric("run.wall_s"), "%.1f")});
    }
  } else if (table == "scaling") {
    t.header = {"material", "points", "a", "a_experiment", "mu", "b", "mu/(3(2+mu))", "C0", "C0_at_a_experiment",
                "A_core", "beta_core", "a_apparent"};
    for (const auto& [mat, s] : piSeries(pts)) {
      if (distinctSpeeds(s.v) < 2) {
        t.rows.push_back({mat, std::to_string(s.v.size()), "(needs 2+ speeds)", fmt(experimentalA(mat), "%.2f")});
        continue;
      }
      double pi4 = 0.0;
      for (double q : s.pi4) pi4 += q / double(s.pi4.size());
      const auto f = analysis::fitPiScaling(s.pi2, s.piR, pi4);
      std::string A = "", beta = "";
      std::vector<double> x, y;
      for (size_t i = 0; i < s.v.size(); ++i)
        if (s.core[i] > 0 && s.cs0[i] > 0) {
          x.push_back(s.v[i] / s.cs0[i]);
          y.push_back(s.core[i]);
        }
      if (x.size() >= 2) {
        const auto c = analysis::fitPowerLaw(x, y);  // P/P_0 = A (v/c_s0)^beta (MODEL.md 6)
        A = fmt(c.coefficient(), "%.4g");
        beta = pm(c.exponent, c.se_exponent);
      }
      // The planning C0 (material library, crater plan): at the experiments' a, over the points
      // whose target was at least 1.5 x their crater (MODEL.md 8).
      std::string c0_exp = "";
      std::vector<double> p2, pR;
      for (size_t i = 0; i < s.v.size(); ++i)
        if (s.target_ok[i]) { p2.push_back(s.pi2[i]); pR.push_back(s.piR[i]); }
      if (std::isfinite(experimentalA(mat)) && !p2.empty())
        c0_exp = fmt(analysis::C0AtExponent(p2, pR, pi4, experimentalA(mat)), "%.3f") + " (" +
                 std::to_string(p2.size()) + " of " + std::to_string(s.v.size()) + ")";
      // The same fit to the apparent radius: an integral of the profile, it does not jump by a bin
      // with the rim crest, so it scatters less between runs (docs/validation.md, rz vs 3d).
      std::string a_app = "";
      std::vector<double> p2a, pRa, va;
      for (size_t i = 0; i < s.v.size(); ++i)
        if (std::isfinite(s.piR_app[i])) { p2a.push_back(s.pi2[i]); pRa.push_back(s.piR_app[i]); va.push_back(s.v[i]); }
      if (distinctSpeeds(va) >= 2) {
        const auto fa = analysis::fitPowerLaw(p2a, pRa);
        a_app = pm(fa.exponent, fa.se_exponent) + " (" + std::to_string(p2a.size()) + ")";
      }
      t.rows.push_back({mat, std::to_string(f.n), pm(f.a, f.se_a), fmt(experimentalA(mat), "%.2f"), pm(f.mu, f.se_mu),
                        pm(f.b, f.se_b, "%.4f"), fmt(f.mu / (3 * (2 + f.mu)), "%.4f"),
                        fmt(f.C0, "%.4g") + " (±" + fmt(f.se_log10_C0, "%.2f") + " dex)", c0_exp, A, beta, a_app});
    }
  } else if (table == "convergence") {
    const std::string ax = convergenceAxis(pts, axis);
    const bool by_h = ax == "resolution.h";
    auto groups = ensembleGroups(pts);
    if (std::any_of(groups.begin(), groups.end(), [](const EnsembleGroup& g) { return g.members.size() > 1; }))
      return pooledConvergence(ax, by_h, groups);
    std::vector<const PointData*> v;
    for (const auto& p : pts) v.push_back(&p);
    auto key = [&](const PointData* p) { return valueAt(p->scene, ax).is_number() ? valueAt(p->scene, ax).get<double>() : NAN; };
    std::sort(v.begin(), v.end(), [&](auto* a, auto* b) { return key(a) < key(b); });
    // Reference: the finest run (smallest h) or the largest target.
    const PointData* ref = v.empty() ? nullptr : (by_h ? v.front() : v.back());
    t.header = {ax, "R_rim_cm", "change_vs_reference_pct", "d_c_cm", "particles", "steps", "wall_s", "reference"};
    for (const auto* p : v) {
      const double R = p->metric("crater.rim_radius_m"), R0 = ref->metric("crater.rim_radius_m");
      t.rows.push_back({fmt(key(p), "%.5g"), fmt(100 * R, "%.3f"), fmt(100 * (R - R0) / R0, "%+.1f"),
                        fmt(100 * p->metric("crater.depth_m"), "%.3f"), fmt(p->metric("run.particles"), "%.0f"),
                        fmt(p->metric("run.steps"), "%.0f"), fmt(p->metric("run.wall_s"), "%.1f"), p == ref ? "yes" : ""});
    }
  } else if (table == "porosity-poisson") {
    t.header = {"material", "porosity", "poisson", "R_rim_cm", "d_c_cm"};
    for (const auto& p : pts)
      t.rows.push_back({materialOf(p), fmt(p.scene["target"]["porosity"].get<double>()),
                        fmt(p.scene["target"]["poisson"].get<double>()), fmt(100 * p.metric("crater.rim_radius_m"), "%.3f"),
                        fmt(100 * p.metric("crater.depth_m"), "%.3f")});
  } else if (table == "ensemble") {
    // One row per point of the study, its replicate members pooled (study.hpp: "replicates").
    t.header = {"point", "geometry", "members", "rim_found", "R_rim_mean_cm", "R_rim_sd_cm", "R_rim_se_cm",
                "R_rim_min_cm", "R_rim_max_cm", "d_c_mean_cm", "d_c_se_cm", "t_end_mean_ms", "energy_error_max",
                "wall_s_mean", "R_app_mean_cm", "R_app_se_cm", "V_app_mean_cm3", "V_app_se_cm3"};
    for (const auto& g : ensembleGroups(pts)) {
      const GroupStats st = statsOf(g);
      t.rows.push_back({g.label, geometryOf(*g.members.front()), std::to_string(g.members.size()), std::to_string(st.found),
                        fmt(st.R.mean, "%.3f"), fmt(st.R.sd, "%.3f"), fmt(st.R.se, "%.3f"), fmt(st.R.min, "%.3f"),
                        fmt(st.R.max, "%.3f"), fmt(st.d.mean, "%.3f"), fmt(st.d.se, "%.3f"), fmt(st.t_end_ms.mean, "%.1f"),
                        fmt(st.energy_error_max, "%.3g"), fmt(st.wall.mean, "%.1f"), fmt(st.R_app.mean, "%.3f"),
                        fmt(st.R_app.se, "%.3f"), fmt(st.V_app.mean, "%.2f"), fmt(st.V_app.se, "%.2f")});
    }
  } else {
    throw SceneError("--table " + table + ": expected runs, scaling, convergence, porosity-poisson or ensemble");
  }
  return t;
}

json figureData(const std::string& figure, const std::vector<PointData>& pts, const std::string& axis) {
  json d = {{"figure", figure}};
  if (figure == "scaling") {
    json mats = json::array();
    for (const auto& [mat, s] : piSeries(pts)) {
      json m = {{"material", mat}, {"pi_2", s.pi2}, {"pi_R", s.piR}, {"a_experiment", experimentalA(mat)}};
      if (distinctSpeeds(s.v) >= 2) {
        const auto f = analysis::fitPowerLaw(s.pi2, s.piR);
        m["fit"] = {{"a", f.exponent}, {"log10_K", f.log10_coefficient}, {"se_a", f.se_exponent}};
      }
      mats.push_back(m);
    }
    d["materials"] = mats;
  } else if (figure == "attenuation") {
    json runs = json::array();
    for (const auto& p : pts) {
      if (!fs::exists(p.dir + "/attenuation.csv")) continue;
      runs.push_back({{"label", runLabel(p)},
                      {"csv", p.dir + "/attenuation.csv"},
                      {"alpha", p.metric("diagnostics.attenuation.alpha")}, {"B", p.metric("diagnostics.attenuation.B")}});
    }
    d["runs"] = runs;
  } else if (figure == "peak-pressure") {
    json runs = json::array();
    for (const auto& p : pts) {
      const json& pk = p.node("diagnostics.peak_pressure");
      if (!pk.is_object()) continue;  // results of engines before the envelope
      json r = {{"label", runLabel(p)}, {"curve", pk.value("curve", json::array())}};
      if (pk.contains("alpha")) r["fit"] = {{"alpha", pk["alpha"]}, {"B", pk["B"]}, {"range", pk["fit_range_l_over_rp"]}};
      runs.push_back(r);
    }
    d["runs"] = runs;
  } else if (figure == "seismic") {
    json runs = json::array();
    for (const auto& p : pts) {
      const json& pk = p.node("diagnostics.peak_vertical_acceleration");
      if (!pk.is_object()) continue;
      json r = {{"label", runLabel(p)},
                {"curve", pk.value("curve", json::array())}, {"depth_m", pk.value("depth_m", 0.0)}};
      if (pk.contains("fit")) r["fit"] = pk["fit"];
      runs.push_back(r);
    }
    d["runs"] = runs;
  } else if (figure == "sound-speed") {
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
    d["materials"] = mats;
  } else if (figure == "profile") {
    json runs = json::array();
    for (const auto& p : pts) {
      std::string label;  // the point's grid coordinates, "field=value, ..."
      for (const auto& [k, v] : p.coords.items())
        if (k != "replicate_of") label += (label.empty() ? "" : ", ") + k + "=" + v.dump();
      runs.push_back({{"label", label}, {"csv", p.dir + "/profile.csv"}, {"R_rim_m", p.metric("crater.rim_radius_m")}});
    }
    d["runs"] = runs;
  } else if (figure == "ensemble") {
    json groups = json::array();
    for (const auto& g : ensembleGroups(pts)) {
      const GroupStats st = statsOf(g);
      json gj = {{"label", g.label}, {"geometry", geometryOf(*g.members.front())}, {"R_rim_cm", st.R_cm}};
      if (std::isfinite(st.R.mean)) gj["mean"] = st.R.mean;
      if (std::isfinite(st.R.sd)) gj["sd"] = st.R.sd, gj["se"] = st.R.se;
      groups.push_back(gj);
    }
    d["groups"] = groups;
  } else if (figure == "tradeoff") {
    const Table t = reportTable("convergence", pts, axis);
    json rows = json::array();
    for (const auto& r : t.rows) rows.push_back(r);
    d["axis"] = t.header[0];
    d["columns"] = t.header;
    d["rows"] = rows;
  } else {
    throw SceneError("--figure " + figure + ": expected scaling, attenuation, peak-pressure, seismic, sound-speed, profile, tradeoff or ensemble");
  }
  return d;
}

namespace {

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

int drawFigure(const json& data, const std::string& out) {
  const std::string tmp = out + ".data.json";
  writeFileAtomic(tmp, data.dump());
  // Debian's matplotlib lives with /usr/bin/python3 (a pyenv python3 may come first on PATH).
  const std::string py = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string script = plotScript();
  const pid_t pid = fork();
  if (pid == 0) {
    execl(py.c_str(), py.c_str(), script.c_str(), tmp.c_str(), out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  fs::remove(tmp);
  const int rc = WIFEXITED(st) ? WEXITSTATUS(st) : 1;
  if (rc != 0) std::fprintf(stderr, "sweep: plotting %s failed (exit %d; needs python3-matplotlib)\n", out.c_str(), rc);
  return rc;
}

}  // namespace

int runReport(const std::string& study_file, const std::string& table, const ViewOptions& o,
              const std::string& figures_dir, const std::string& axis) {
  const auto pts = loadPoints(study_file, o);
  std::cout << reportTable(table, pts, axis).render(o.format);
  if (!figures_dir.empty()) {
    fs::create_directories(figures_dir);
    for (const std::string f : {"scaling", "attenuation", "peak-pressure", "seismic", "sound-speed", "profile", "tradeoff", "ensemble"})
      if (drawFigure(figureData(f, pts, axis), figures_dir + "/" + f + ".png") != 0) return 1;
  }
  return 0;
}

int runPlot(const std::string& study_file, const std::string& figure, const std::string& out, const ViewOptions& o,
            const std::string& axis) {
  const auto pts = loadPoints(study_file, o);
  return drawFigure(figureData(figure, pts, axis), out);
}

}  // namespace crater::sweep
