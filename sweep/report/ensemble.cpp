#include "report/ensemble.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace crater::sweep {

Spread spread(const std::vector<double>& v) {
  Spread s;
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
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
      if (g.label.empty()) {
        // The point's fields are all in its block's set: the run's label, and the replicates'
        // kind where blocks differ only in that (studies/replicate_kinds.json).
        g.label = runLabel(p);
        const auto& res = p.scene.contains("resolution") ? p.scene["resolution"] : nlohmann::json::object();
        if (p.coords.contains("replicate_of"))
          g.label += res.contains("jitter") ? ", jitter " + fmt(res["jitter"].get<double>()) + " h" : ", field replicates";
        if (p.scene.contains("numerics") && p.scene["numerics"].value("time_steps", "") == "global") g.label += ", global steps";
      }
      out.push_back(std::move(g));
    }
    out[at[key]].members.push_back(&p);
  }
  return out;
}

GroupStats statsOf(const EnsembleGroup& g) {
  GroupStats s;
  std::vector<double> steps, wall, t_end, R_app, V_app, k_f, k_fcm, a_f;
  for (const PointData* p : g.members) {
    const RunInfo& r = p->result.run;
    steps.push_back(r.steps > 0 ? double(r.steps) : NAN);  // NaN: a result without it
    wall.push_back(r.wall_s);
    t_end.push_back(1e3 * r.t_end_s);
    if (std::isfinite(r.energy_error)) s.energy_error_max = std::max(s.energy_error_max, std::abs(r.energy_error));
    if (r.suspect) {
      ++s.suspect;
      continue;
    }
    const PeakAccelerationResult& pk = p->result.diagnostics.peak_acceleration;
    if (pk.filtered_fitted) {
      k_f.push_back(pk.filtered_fit.exponent);
      a_f.push_back(pk.filtered_at_rim);
    }
    if (pk.fitted_cm) k_fcm.push_back(pk.filtered_fit_cm.exponent);
    const CraterMetrics& c = p->result.crater;
    if (c.apparent_found) {
      R_app.push_back(100 * c.apparent_radius);
      V_app.push_back(1e6 * c.apparent_volume);
    }
    if (c.found) {
      ++s.found;
      s.R_cm.push_back(100 * c.rim_radius);
      s.d_cm.push_back(100 * c.depth);
    }
  }
  s.R = spread(s.R_cm);
  s.d = spread(s.d_cm);
  s.steps = spread(steps);
  s.wall = spread(wall);
  s.t_end_ms = spread(t_end);
  s.R_app = spread(R_app);
  s.V_app = spread(V_app);
  s.k_filtered = spread(k_f);
  s.k_filtered_cm = spread(k_fcm);
  s.a_rim_filtered = spread(a_f);
  return s;
}

std::string meanSe(const Spread& s, const char* f) {
  return std::isfinite(s.se) ? pm(s.mean, s.se, f) : fmt(s.mean, f);
}

bool resolvedAt2Sigma(const Spread& a, const Spread& b) {
  return std::abs(b.mean - a.mean) > 2.0 * std::hypot(a.se, b.se);
}

std::string difference(const Spread& a, const Spread& b) {
  const double se = std::hypot(a.se, b.se);
  if (!std::isfinite(se) || !(se > 0.0) || !std::isfinite(a.mean) || !std::isfinite(b.mean)) return "";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%+.1f%% (%.1f sigma)%s", 100.0 * (b.mean / a.mean - 1.0), (b.mean - a.mean) / se,
                resolvedAt2Sigma(a, b) ? " *" : "");
  return buf;
}

size_t distinctSpeeds(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  size_t n = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if (i == 0 || v[i] - v[i - 1] > 1e-6 * std::abs(v[i])) ++n;
  return n;
}

}  // namespace crater::sweep
