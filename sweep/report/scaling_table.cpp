// `sweep report --table scaling`: the pi-scaling fit per material (docs/model.md 7),
// from the pi groups each result holds.
#include <cmath>
#include <map>

#include "pi_scaling.hpp"
#include "report/ensemble.hpp"
#include "report/figures.hpp"
#include "report/report_tables.hpp"

namespace crater::sweep {

std::map<std::string, MaterialSeries> piSeries(const std::vector<PointData>& pts) {
  std::map<std::string, MaterialSeries> out;
  for (const auto& p : pts) {
    const ScalingResult s = scalingOf(p);
    const CraterMetrics& c = p.result.crater;
    if (!s.known || !(c.rim_radius > 0) || !c.found) continue;
    auto& m = out[materialOf(p)];
    m.pi2.push_back(s.pi_2);
    m.piR.push_back(s.pi_R);
    m.piR_app.push_back(s.pi_R_apparent);
    m.pi4.push_back(s.pi_4);
    m.v.push_back(p.scene["projectile"]["speed"].get<double>());
    const DiagnosticsResult& d = p.result.diagnostics;
    m.core.push_back(d.core.resolved ? d.core.peak / d.P0 : NAN);
    m.cs0.push_back(d.cs0);
    const PeakAccelerationResult& pk = d.peak_acceleration;
    m.seismic_k.push_back(pk.fitted ? pk.fit.exponent : NAN);
    m.seismic_rim.push_back(pk.fitted ? pk.fit.coefficient() : NAN);
    const auto& tr = p.scene["target"].contains("radius") ? p.scene["target"]["radius"] : nlohmann::json();
    m.target_ok.push_back(!tr.is_number() || tr.get<double>() >= 1.5 * c.rim_radius);
    m.experiment_a = s.experiment_a;
  }
  return out;
}

namespace {

/// P/P_0 = A (v/c_s0)^beta over the points that resolved the core (docs/model.md 6).
void coreFit(const MaterialSeries& s, std::string& A, std::string& beta) {
  std::vector<double> x, y;
  for (size_t i = 0; i < s.v.size(); ++i)
    if (s.core[i] > 0 && s.cs0[i] > 0) {
      x.push_back(s.v[i] / s.cs0[i]);
      y.push_back(s.core[i]);
    }
  if (x.size() < 2) return;
  const auto c = analysis::fitPowerLaw(x, y);
  A = fmt(c.coefficient(), "%.4g");
  beta = pm(c.exponent, c.se_exponent);
}

/// The planning C0 (material library, crater plan): at the experiments' a, over the points whose
/// target was at least 1.5 x their crater (docs/model.md 8).
std::string plannedC0(const MaterialSeries& s, double pi4) {
  std::vector<double> p2, pR;
  for (size_t i = 0; i < s.v.size(); ++i)
    if (s.target_ok[i]) { p2.push_back(s.pi2[i]); pR.push_back(s.piR[i]); }
  if (!std::isfinite(s.experiment_a) || p2.empty()) return "";
  return fmt(analysis::C0AtExponent(p2, pR, pi4, s.experiment_a), "%.3f") + " (" + std::to_string(p2.size()) + " of " +
         std::to_string(s.v.size()) + ")";
}

/// The same fit to the apparent radius: an integral of the profile, it does not jump by a bin
/// with the rim crest, so it scatters less between runs (docs/validation.md).
std::string apparentA(const MaterialSeries& s) {
  std::vector<double> p2a, pRa, va;
  for (size_t i = 0; i < s.v.size(); ++i)
    if (std::isfinite(s.piR_app[i])) { p2a.push_back(s.pi2[i]); pRa.push_back(s.piR_app[i]); va.push_back(s.v[i]); }
  if (distinctSpeeds(va) < 2) return "";
  const auto fa = analysis::fitPowerLaw(p2a, pRa);
  return pm(fa.exponent, fa.se_exponent) + " (" + std::to_string(p2a.size()) + ")";
}

/// The seismic decay per material: the mean +- standard error of the runs' exponents k, and the
/// geometric mean of their peaks at the rim (docs/model.md 6), over the fitted runs.
void seismicFit(const MaterialSeries& s, std::string& k, std::string& at_rim) {
  std::vector<double> ks, log_rim;
  for (size_t i = 0; i < s.seismic_k.size(); ++i)
    if (std::isfinite(s.seismic_k[i]) && s.seismic_rim[i] > 0) {
      ks.push_back(s.seismic_k[i]);
      log_rim.push_back(std::log10(s.seismic_rim[i]));
    }
  if (ks.empty()) return;
  const Spread sk = spread(ks);
  k = (ks.size() > 1 ? pm(sk.mean, sk.se) : fmt(sk.mean, "%.3f")) + " (" + std::to_string(ks.size()) + ")";
  at_rim = fmt(std::pow(10.0, spread(log_rim).mean), "%.3g");
}

}  // namespace

Table scalingTable(const std::vector<PointData>& pts, const std::string&) {
  Table t;
  t.header = {"material", "points", "a", "a_experiment", "mu", "b", "mu/(3(2+mu))", "C0", "C0_at_a_experiment",
              "A_core", "beta_core", "a_apparent", "k_seismic", "a_z_rim_m_s2"};
  for (const auto& [mat, s] : piSeries(pts)) {
    if (distinctSpeeds(s.v) < 2) {
      t.rows.push_back({mat, std::to_string(s.v.size()), "(needs 2+ speeds)", fmt(s.experiment_a, "%.2f")});
      continue;
    }
    double pi4 = 0.0;
    for (double q : s.pi4) pi4 += q / double(s.pi4.size());
    const auto f = analysis::fitPiScaling(s.pi2, s.piR, pi4);
    std::string A, beta;
    coreFit(s, A, beta);
    std::string k, at_rim;
    seismicFit(s, k, at_rim);
    t.rows.push_back({mat, std::to_string(f.n), pm(f.a, f.se_a), fmt(s.experiment_a, "%.2f"), pm(f.mu, f.se_mu),
                      pm(f.b, f.se_b, "%.4f"), fmt(f.mu / (3 * (2 + f.mu)), "%.4f"),
                      fmt(f.C0, "%.4g") + " (±" + fmt(f.se_log10_C0, "%.2f") + " dex)", plannedC0(s, pi4), A, beta,
                      apparentA(s), k, at_rim});
  }
  return t;
}

}  // namespace crater::sweep
