// `sweep report --table published`: the published runs of the model (docs/model.md 5, the
// results table of the study MODEL.md restates) beside this study's runs of the same sand and
// speed, with the difference per cell. The published values are data to compare against, never
// inputs: nothing in the engine reads them.
#include <cmath>

#include "report/ensemble.hpp"
#include "report/report_tables.hpp"

namespace crater::sweep {

namespace {

struct PublishedRun {
  int run;
  const char* sand;
  double v;         ///< impact speed [m/s]
  double R_rim;     ///< rim radius [cm]
  double d_c;       ///< depth from the rim top [cm]
  double alpha, B;  ///< attenuation at shock arrival, P/P_0 = 10^B (l/r_p)^-alpha
};

// Full 3d, h = 0.258 cm, porosity 0.4, Poisson 0.25, to 0.3 s after impact.
constexpr PublishedRun kPublished[] = {
    {1, "glass", 100, 6.0, 2.9, 2.46, 5.22},   {2, "glass", 200, 6.6, 3.5, 2.51, 5.65},
    {3, "glass", 300, 9.2, 3.9, 2.54, 5.94},   {4, "glass", 1000, 14.0, 5.9, 2.46, 6.59},
    {5, "quartz", 100, 4.7, 2.5, 2.48, 5.19},  {6, "quartz", 200, 6.1, 2.6, 2.53, 5.61},
    {7, "quartz", 300, 7.7, 2.8, 2.56, 5.89},  {8, "quartz", 1000, 10.8, 4.3, 2.57, 6.61}};

/// The finite values, pooled; their mean (ensemble.hpp's spread).
struct Pool {
  std::vector<double> v;
  void add(double x) {
    if (std::isfinite(x)) v.push_back(x);
  }
  size_t n() const { return v.size(); }
  double value() const { return spread(v).mean; }
  /// "mean ± se" with replicates, the mean alone otherwise.
  std::string text(const char* f) const { return meanSe(spread(v), f); }
};

std::string percent(double ours, double theirs) {
  return std::isfinite(ours) ? fmt(100.0 * (ours / theirs - 1.0), "%+.0f%%") : "";
}

bool isReferenceBed(const PointData& p) {
  const auto& t = p.scene["target"];
  return std::abs(t.value("porosity", 0.4) - 0.4) < 1e-9 && std::abs(t.value("poisson", 0.25) - 0.25) < 1e-9;
}

}  // namespace

Table publishedTable(const std::vector<PointData>& pts, const std::string&) {
  Table t;
  t.header = {"run", "sand", "v_m_s", "runs", "R_rim_pub_cm", "R_rim_cm", "R_rim_diff", "d_c_pub_cm", "d_c_cm",
              "d_c_diff", "alpha_pub", "alpha", "alpha_peak", "B_pub", "B", "B_peak"};
  for (const PublishedRun& pub : kPublished) {
    // Replicates of one point, or several points of the same sand and speed, are pooled.
    Pool R, d, a, B, ap, Bp;
    for (const auto& p : pts) {
      if (p.scene["target"].is_null() || materialOf(p) != pub.sand || !isReferenceBed(p)) continue;
      if (!(std::abs(speedOf(p) - pub.v) <= 0.01 * pub.v)) continue;
      const CraterMetrics& c = p.result.crater;
      const DiagnosticsResult& dg = p.result.diagnostics;
      R.add(c.found ? 100.0 * c.rim_radius : NAN);
      d.add(c.found ? 100.0 * c.depth : NAN);
      a.add(dg.attenuation.fit.fitted ? dg.attenuation.fit.alpha : NAN);
      B.add(dg.attenuation.fit.fitted ? dg.attenuation.fit.B : NAN);
      ap.add(dg.peak_pressure.fit.fitted ? dg.peak_pressure.fit.alpha : NAN);
      Bp.add(dg.peak_pressure.fit.fitted ? dg.peak_pressure.fit.B : NAN);
    }
    if (R.n() == 0 && d.n() == 0 && a.n() == 0) continue;
    t.rows.push_back({std::to_string(pub.run), pub.sand, fmt(pub.v), std::to_string(std::max(R.n(), a.n())),
                      fmt(pub.R_rim, "%.1f"), R.text("%.2f"), percent(R.value(), pub.R_rim),
                      fmt(pub.d_c, "%.1f"), d.text("%.2f"), percent(d.value(), pub.d_c),
                      fmt(pub.alpha, "%.2f"), fmt(a.value(), "%.2f"), fmt(ap.value(), "%.2f"), fmt(pub.B, "%.2f"),
                      fmt(B.value(), "%.2f"), fmt(Bp.value(), "%.2f")});
  }
  return t;
}

}  // namespace crater::sweep
