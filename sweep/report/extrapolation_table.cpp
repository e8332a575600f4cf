// `sweep report --table extrapolation`: what each crater measure would be at h -> 0, and the
// finest run's numerical error, from the three finest resolutions of each scheme.
//
// Richardson extrapolation with the observed order and the grid convergence index (GCI) of
// Celik et al. (2008, J. Fluids Eng. 130, 078001), for refinement ratios that need not be equal:
// with h1 < h2 < h3, r21 = h2 / h1, r32 = h3 / h2, e21 = f2 - f1, e32 = f3 - f2, the order p
// follows from e32 / e21 = r21^p (r32^p - 1) / (r21^p - 1) (Celik's equation without its
// absolute values, so that a sequence whose steps grow is called diverging);
// f(h -> 0) = (r21^p f1 - f2) / (r21^p - 1), GCI = 1.25 |e21 / f1| / (r21^p - 1). It needs the
// two steps to have one sign (monotone convergence) and each to be resolved at 2 sigma of the
// replicates' standard errors; otherwise the row says which and gives no extrapolation.
#include <algorithm>
#include <cmath>
#include <map>

#include "report/ensemble.hpp"
#include "report/report_tables.hpp"

namespace crater::sweep {

namespace {

/// The scheme a group belongs to: its scene without the fields a refinement changes.
std::string familyKey(const PointData& p) {
  nlohmann::json s = p.scene;
  if (s.contains("resolution")) {
    nlohmann::json& r = s["resolution"];
    // A projectile of its own lattice stays apart from one on the sand's: fitted, or its
    // spacing in units of h.
    if (r.contains("projectile_h"))
      r["projectile_h"] = fittedProjectile(p) ? nlohmann::json("fitted")
                                              : nlohmann::json(r["projectile_h"].get<double>() / r["h"].get<double>());
    for (const char* k : {"h", "seed"}) r.erase(k);
  }
  if (s.contains("projectile") && s["projectile"].is_object()) s["projectile"].erase("speed");  // field replicates
  return s.dump();
}

/// The run's label without its "h ... cm" part.
std::string familyLabel(const PointData& p) {
  std::string l = runLabel(p);
  const size_t a = l.find(", h ");
  if (a == std::string::npos) return l;
  const size_t b = l.find(" cm", a);
  return b == std::string::npos ? l : l.erase(a, b + 3 - a);
}

}  // namespace

RichardsonEstimate richardson(double h1, double f1, double se1, double h2, double f2, double se2, double h3, double f3,
                              double se3) {
  RichardsonEstimate e;
  const double e21 = f2 - f1, e32 = f3 - f2;
  auto resolved = [](double d, double a, double b) {
    const double s = std::sqrt((std::isfinite(a) ? a * a : 0.0) + (std::isfinite(b) ? b * b : 0.0));
    return std::abs(d) > 2.0 * s;
  };
  if (!(std::isfinite(f1) && std::isfinite(f2) && std::isfinite(f3))) {
    e.status = "a level has no value";
    return e;
  }
  if (!resolved(e21, se1, se2) || !resolved(e32, se2, se3)) {
    e.status = "a step within 2 se: no order";
    return e;
  }
  if (e21 * e32 < 0.0) {
    e.status = "oscillating: no order";
    return e;
  }
  // One sign: f = f0 + C h^p gives e32 / e21 = r21^p (r32^p - 1) / (r21^p - 1), which rises
  // with p from ln r32 / ln r21 at p -> 0. At or below that the steps do not shrink as h does
  // (p <= 0: no convergence to extrapolate); above it, p by bisection. (Celik et al.'s fixed
  // point takes |ln|...||, which turns a diverging sequence into a spurious positive order.)
  const double r21 = h2 / h1, r32 = h3 / h2, q = e32 / e21;
  auto ratio = [&](double p) { return std::pow(r21, p) * (std::pow(r32, p) - 1.0) / (std::pow(r21, p) - 1.0); };
  if (q <= std::log(r32) / std::log(r21)) {
    e.status = "diverging: the steps do not shrink with h";
    return e;
  }
  double lo = 1e-9, hi = 20.0;
  if (ratio(hi) < q) {
    e.status = "order above 20";
    return e;
  }
  for (int it = 0; it < 200 && hi - lo > 1e-13; ++it) {
    const double mid = 0.5 * (lo + hi);
    (ratio(mid) < q ? lo : hi) = mid;
  }
  const double p = 0.5 * (lo + hi);
  e.order = p;
  const double rp = std::pow(r21, p);
  e.extrapolated = (rp * f1 - f2) / (rp - 1.0);
  e.gci_fine = 1.25 * std::abs(e21 / f1) / (rp - 1.0);
  e.status = "monotone";
  return e;
}

Table extrapolationTable(const std::vector<PointData>& pts, const std::string&) {
  Table t;
  t.header = {"scheme", "measure", "h_cm", "values_cm", "order", "extrapolated_cm", "gci_finest_pct",
              "finest_minus_extrapolated_pct", "status"};
  std::map<std::string, std::vector<EnsembleGroup>> families;
  std::vector<std::string> order;  // first appearance: the same table every time
  for (auto& g : ensembleGroups(pts)) {
    const std::string k = familyKey(*g.members.front());
    if (!families.count(k)) order.push_back(k);
    families[k].push_back(std::move(g));
  }
  for (const auto& k : order) {
    auto& groups = families[k];
    std::vector<std::pair<double, GroupStats>> levels;
    for (const auto& g : groups) levels.emplace_back(g.members.front()->scene["resolution"]["h"].get<double>(), statsOf(g));
    std::stable_sort(levels.begin(), levels.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    if (levels.size() < 3) continue;
    const std::string label = familyLabel(*groups.front().members.front());
    const auto& [h1, s1] = levels[0];
    const auto& [h2, s2] = levels[1];
    const auto& [h3, s3] = levels[2];
    const std::vector<std::pair<const char*, Spread GroupStats::*>> measures = {
        {"R_rim", &GroupStats::R}, {"d_c", &GroupStats::d}, {"R_app", &GroupStats::R_app}};
    for (const auto& [name, field] : measures) {
      const Spread &a = s1.*field, &b = s2.*field, &c = s3.*field;
      const RichardsonEstimate e = richardson(h1, a.mean, a.se, h2, b.mean, b.se, h3, c.mean, c.se);
      const std::string hs = fmt(100 * h3, "%.4g") + " / " + fmt(100 * h2, "%.4g") + " / " + fmt(100 * h1, "%.4g");
      const std::string vs = meanSe(c) + " / " + meanSe(b) + " / " + meanSe(a);
      const bool has = std::isfinite(e.extrapolated);
      t.rows.push_back({label, name, hs, vs, has ? fmt(e.order, "%.2f") : "", has ? fmt(e.extrapolated, "%.3f") : "",
                        has ? fmt(100 * e.gci_fine, "%.1f") : "",
                        has ? fmt(100 * (a.mean - e.extrapolated) / e.extrapolated, "%+.1f") : "", e.status});
    }
  }
  return t;
}

}  // namespace crater::sweep
