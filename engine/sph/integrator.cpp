#include "sph/integrator.hpp"

#include <cmath>
#include <tuple>

namespace crater {

namespace {
/// to = from + dt * rate for every evolved scalar of particle i (the registries'
/// Particles::evolvedScalars and Rates::scalarRates, zipped).
template <class To, class From, class Rate, size_t... k>
void advanceEach(To t, From f, Rate d, double dt, size_t i, std::index_sequence<k...>) {
  ((std::get<k>(t)[i] = std::get<k>(f)[i] + dt * std::get<k>(d)[i]), ...);
}
void advanceScalars(const Particles& from, const Rates& r, double dt, size_t i, Particles& to) {
  constexpr size_t n = std::tuple_size_v<decltype(to.evolvedScalars())>;
  static_assert(n == std::tuple_size_v<decltype(r.scalarRates())>, "a rate for every evolved scalar");
  advanceEach(to.evolvedScalars(), from.evolvedScalars(), r.scalarRates(), dt, i, std::make_index_sequence<n>{});
}
}  // namespace

void Integrator::advance(const Particles& from, const Particles& vel_src, const Rates& r, double dt, Particles& to) {
  const size_t n = from.size();
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) {
    if (!from.fixed[i]) {
      to.x[i] = from.x[i] + dt * vel_src.v[i];
      to.v[i] = from.v[i] + dt * r.dv[i];
    }
    advanceScalars(from, r, dt, i, to);
    Mat3 S = from.S[i] + dt * r.dS[i];
    S = 0.5 * (S + S.transpose());
    S -= (S.trace() / 3.0) * Mat3::Identity();
    to.S[i] = S;
  }
}

void Integrator::applyYield(Particles& P, const std::vector<Material>& mats) {
  const size_t n = P.size();
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) {
    const Material& m = mats[P.material[i]];
    radialReturn(P.S[i], m.yieldStrength(m.pressure(P.rho[i])));
  }
}

void Integrator::applyBoundaries(Particles& P, size_t i, const SolverConfig& cfg) {
  for (const GhostRule& g : cfg.ghosts) {
    const int a = g.axis;
    double& q = P.x[i][a];
    if (g.kind == GhostRule::Mirror) {
      if (q < g.lo) { q = 2.0 * g.lo - q; P.v[i][a] = -P.v[i][a]; }
    } else if (g.kind == GhostRule::MirrorUpper) {
      if (q > g.hi) { q = 2.0 * g.hi - q; P.v[i][a] = -P.v[i][a]; }
    } else {
      const double L = g.hi - g.lo;
      if (q < g.lo) q += L;
      else if (q >= g.hi) q -= L;
    }
  }
}

void Integrator::applyBoundaries(Particles& P, const SolverConfig& cfg) {
  if (cfg.ghosts.empty()) return;
  const size_t n = P.size();
#pragma omp parallel for schedule(static)
  for (size_t i = 0; i < n; ++i) applyBoundaries(P, i, cfg);
}

double Integrator::step(Particles& P, RateEvaluator& ev, double dt_max) {
  // Predictor: half step with the rates at t_n.
  ev.evaluate(P, r0_);
  const double dt = std::min(r0_.dt_limit, dt_max);
  half_ = P;
  advance(P, P, r0_, 0.5 * dt, half_);
  applyBoundaries(half_, ev.config());
  applyYield(half_, ev.materials());
  // Corrector: full step with the rates at the midpoint (positions move with v_{n+1/2}).
  ev.evaluate(half_, r1_);
  advance(P, half_, r1_, dt, P);
  applyBoundaries(P, ev.config());
  applyYield(P, ev.materials());
  return dt;
}

}  // namespace crater
