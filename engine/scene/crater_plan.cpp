#include "scene/crater_plan.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "pi_scaling.hpp"
#include "scene/particle_count.hpp"

namespace crater {

namespace {
/// Wall time per particle and step (two rate evaluations) on the 2-core machine of
/// docs/performance.md, for the bound ("at most"). Global steps (studies/rz_vs_3d.json): 1.20 and
/// 1.39 us for the 3d quarter, 0.94 and 0.69 us for rz, at h = 0.5 and 0.25 cm; the 3d figure,
/// so that the bound is not optimistic. Individual steps pay the bookkeeping of the stages on
/// top: 1.46 us on the 3d quarter of the reference scene (2 threads, 8fdaf4c; docs/performance.md,
/// the 3d reference run), 1.40-1.56 us for the reference rz scene (4 replicates, one thread each,
/// two at a time); the larger, again.
constexpr double kSecondsPerParticleStep = 1.2e-6;
constexpr double kSecondsPerParticleStepIndividual = 1.6e-6;
/// The expected cost: one core's wall time per particle-step of this build (c9cd669), after the
/// settling (docs/performance.md, "What crater plan expects"): rz 0.83-0.99 us (the reference at
/// 0.129 cm to its automatic end, uniform and graded, one thread each, two at a time; 0.96 us
/// to 20 ms), 3d 2.1 us (the quarter at 0.387 cm to 4 ms). A run on 2 threads against 1: rz
/// 1.25x (the 20 ms run), 3d 1.42x there and 1.65x on whole graded quarters and hemispheres
/// (1.27-1.28 us per particle-step on 2 threads).
constexpr double kRzSecondsPerParticleStep = 1.0e-6;
constexpr double k3dSecondsPerParticleStep = 2.1e-6;
constexpr double kRzTwoThreadSpeedup = 1.25;
constexpr double k3dTwoThreadSpeedup = 1.5;
}  // namespace

ExpectedCost expectedCost(const Scene& s, const CraterPrediction& p, double particle_steps_per_s_of_sim) {
  ExpectedCost e;
  e.end_s = s.run.end_time;
  if (s.run.auto_end && s.projectile.present && p.known && s.gravity > 0.0) {
    // The crater's growth stops after about 0.8 sqrt(D / g) in the gravity regime (Melosh 1989,
    // Impact Cratering: A Geologic Process), D = 2 R its rim diameter; the automatic end stops
    // kPlanSettleFraction end_time after it has formed (AutoEndRule). The reference scenes at
    // 100 m/s: 103.5 (quartz) and 106 ms (glass) against 102-123 ms measured in jitter
    // replicates (docs/performance.md, "What crater plan expects").
    e.formed_s = 0.8 * std::sqrt(2.0 * p.radius / s.gravity);
    e.end_s = std::min(s.run.end_time, e.formed_s + kPlanSettleFraction * s.run.end_time);
  }
  const bool rz = s.geometry == Geometry::RZ;
  e.seconds_per_particle_step = rz ? kRzSecondsPerParticleStep : k3dSecondsPerParticleStep;
  e.two_thread_speedup = rz ? kRzTwoThreadSpeedup : k3dTwoThreadSpeedup;
  e.wall_one_core_s = e.end_s * particle_steps_per_s_of_sim * e.seconds_per_particle_step;
  return e;
}

namespace {

/// Particles and cost of a scene as it would run, counted on its lattice without building it.
nlohmann::json particlesAndCost(const Scene& s, const CraterPrediction& p) {
  const Material tm = s.targetMaterial();
  const ParticleCount n = countParticles(s);
  const double c_sand = tm.granular.vp(tm.granular.rho0() * s.gravity * s.target.depth + 1.0);
  double c = c_sand;
  if (s.projectile.present) c = std::max(c, s.projectileMaterial().elastic.vp());
  const double speed = s.projectile.present ? s.projectile.speed : 0.0;
  // The Courant step (docs/model.md 1) with the fastest signal at the start (usually the
  // projectile's elastic wave); viscosity shortens it for a while after contact. With
  // individual steps each sand particle steps at its own limit, the shortest at the target's
  // floor (the bound taken: the shocked sand's short steps pass in the first milliseconds);
  // the projectile's few particles in the finer bins add little.
  const double dt = s.individual_steps ? s.run.cfl * s.h / c_sand : s.run.cfl * s.h / (c + speed);
  const double steps = s.run.end_time / dt;
  const double per_step = s.individual_steps ? kSecondsPerParticleStepIndividual : kSecondsPerParticleStep;
  // With individual steps a graded target's coarse shells take longer steps (ParticleCount::
  // stepped); with global steps every particle takes the fine one.
  const double per_fine_step = s.individual_steps ? n.stepped : n.total;
  const double wall = steps * per_fine_step * per_step;
  const ExpectedCost e = expectedCost(s, p, per_fine_step / dt);
  nlohmann::json j;
  auto count = [](double v) { return nlohmann::json(static_cast<unsigned long long>(std::llround(v))); };
  j["particles"] = {{"total", count(n.total)}, {"target", count(n.target)}, {"wall", count(n.wall)},
                    {"projectile", count(n.projectile)}, {"exact", n.exact}, {"memory_bytes", n.bytes},
                    {"limit", count(particleLimit(s, n))}};
  j["cost"] = {{"time_step_s", dt},
               {"end_time_s", s.run.end_time},
               {"steps_at_most", std::llround(steps)},
               {"wall_s_at_most", wall},
               {"auto_end", s.run.auto_end},
               {"time_steps", s.individual_steps ? "individual" : "global"},
               {"particles_per_fine_step", per_fine_step},
               {"seconds_per_particle_step", per_step},
               {"expected", {{"end_s", e.end_s},
                             {"crater_formed_s", e.formed_s},
                             {"seconds_per_particle_step_one_core", e.seconds_per_particle_step},
                             {"wall_s_one_core", e.wall_one_core_s},
                             {"wall_s_two_threads", e.wall_one_core_s / e.two_thread_speedup}}}};
  return j;
}

}  // namespace

std::string modelName(const Scene& s) {
  if (s.geometry == Geometry::RZ) return "rz";
  if (s.symmetry_x && s.symmetry_y) return "3d quarter";
  if (s.symmetry_x) return "3d half (symmetry.x)";
  if (s.symmetry_y) return "3d half (symmetry.y)";
  return "3d full";
}

nlohmann::json alternatives(const Scene& s) {
  nlohmann::json out = nlohmann::json::array();
  if (s.target.periodic) return out;  // a periodic box has no mirror plane and no axis
  const CraterPrediction crater = predictCrater(s);  // the same in every geometry
  const bool vertical = !s.projectile.present || s.projectile.angle_deg == 90.0;
  struct Model {
    Geometry g;
    bool x, y;
    const char* set;
    const char* agreement;
  };
  std::vector<Model> models;
  const char* exact = "the same result as the full 3d target, to round-off (test_symmetry_planes)";
  if (vertical && s.target.shape != TargetShape::Box)
    models.push_back({Geometry::RZ, false, false, "--set geometry=rz --set symmetry.x=false --set symmetry.y=false",
                      // Measured on whole craters against the 3d quarter (docs/validation.md,
                      // studies/rz_vs_3d_rp2.json and rz_vs_3d_ensemble.json).
                      "R_rim within 2.2 +- 0.7% of the 3d quarter at r_p / h = 2, 7.7 +- 3.4% below it at r_p / h = 1 "
                      "(docs/validation.md)"});
  if (vertical)
    models.push_back({Geometry::ThreeD, true, true, "--set geometry=3d --set symmetry.x=true --set symmetry.y=true", exact});
  else
    models.push_back({Geometry::ThreeD, false, true, "--set symmetry.x=false --set symmetry.y=true", exact});
  models.push_back({Geometry::ThreeD, false, false, "--set geometry=3d --set symmetry.x=false --set symmetry.y=false",
                    "the reference"});
  for (const Model& m : models) {
    Scene a = s;
    a.geometry = m.g;
    a.symmetry_x = m.x;
    a.symmetry_y = m.y;
    if (modelName(a) == modelName(s)) continue;
    const nlohmann::json pc = particlesAndCost(a, crater);
    std::string agreement = m.agreement;
    if (m.g == Geometry::RZ && s.projectile.present) {
      char here[64];
      std::snprintf(here, sizeof here, "; here r_p / h = %.3g", s.projectile.radius / s.h);
      agreement += here;
    }
    out.push_back({{"model", modelName(a)},
                   {"set", m.set},
                   {"particles", pc["particles"]["total"]},
                   {"wall_s_at_most", pc["cost"]["wall_s_at_most"]},
                   {"wall_s_expected_one_core", pc["cost"]["expected"]["wall_s_one_core"]},
                   {"agreement", agreement}});
  }
  return out;
}

nlohmann::json planScene(const Scene& s) {
  nlohmann::json j;
  const CraterPrediction p = predictCrater(s);
  j["geometry"] = s.geometry == Geometry::RZ ? "rz" : "3d";
  if (p.known) {
    j["prediction"] = {{"a", p.a}, {"mu", p.mu}, {"b", p.b}, {"C0", p.C0}, {"source", p.source},
                       {"rho_t_kg_m3", p.rho_t}, {"m_p_kg", p.m_p}, {"pi_2", p.pi_2}, {"pi_4", p.pi_4},
                       {"crater_radius_m", p.radius}};
  } else {
    j["prediction"] = {{"unknown", p.why_unknown}};
  }
  const double need = p.known ? kTargetOverCrater * p.radius : 0.0;
  j["checks"] = nlohmann::json::array();
  j["checks"].push_back({{"check", "target radius >= 1.5 x predicted crater radius (docs/model.md 8)"},
                         {"value_m", s.target.radius},
                         {"needed_m", need},
                         {"ok", p.known ? s.target.radius >= need : true},
                         {"allowed_small", s.run.allow_small_target}});  // the caller may add crater_run_refuses
  if (s.graded())
    j["checks"].push_back({{"check", "graded radius >= 2 x predicted crater radius (the fine lattice holds the crater)"},
                           {"value_m", s.graded_radius},
                           {"needed_m", 2.0 * (p.known ? p.radius : 0.0)},
                           {"ok", p.known ? s.graded_radius >= 2.0 * p.radius : true}});
  if (s.projectile.present)
    j["checks"].push_back({{"check", "h below the projectile radius (docs/model.md 8)"},
                           {"value_m", s.h},
                           {"needed_m", s.projectile.radius},
                           {"ok", s.h < s.projectile.radius}});
  const nlohmann::json pc = particlesAndCost(s, p);
  j["particles"] = pc["particles"];
  j["cost"] = pc["cost"];
  j["model"] = modelName(s);
  if (!s.geometry_reason.empty()) j["geometry_auto"] = s.geometry_reason;
  // A graded target: its other geometries are not costed (its lattice is built to be counted).
  j["alternatives"] = s.graded() ? nlohmann::json::array() : alternatives(s);
  return j;
}

std::string describeDuration(double seconds) {
  char text[32];
  if (seconds < 120.0) std::snprintf(text, sizeof text, "%.0f s", seconds);
  else if (seconds < 7200.0) std::snprintf(text, sizeof text, "%.1f min", seconds / 60.0);
  else std::snprintf(text, sizeof text, "%.1f h", seconds / 3600.0);
  return text;
}

std::string describePlan(const nlohmann::json& j) {
  std::string out;
  char line[1024];
  const auto& p = j["prediction"];
  if (p.contains("crater_radius_m")) {
    std::snprintf(line, sizeof line,
                  "predicted crater radius %.3g cm (pi-scaling: a = %.3g, mu = %.3g, b = %.3g, C0 = %.3g; "
                  "pi_2 = %.3g, pi_4 = %.3g)\n  scaling source: %s\n",
                  100 * p["crater_radius_m"].get<double>(), p["a"].get<double>(), p["mu"].get<double>(),
                  p["b"].get<double>(), p["C0"].get<double>(), p["pi_2"].get<double>(), p["pi_4"].get<double>(),
                  p["source"].get<std::string>().c_str());
  } else {
    std::snprintf(line, sizeof line, "no crater prediction: %s\n", p["unknown"].get<std::string>().c_str());
  }
  out += line;
  for (const auto& c : j["checks"]) {
    std::snprintf(line, sizeof line, "check %-4s %s: %.4g m against %.4g m%s\n",
                  c["ok"].get<bool>() ? "ok" : "FAIL", c["check"].get<std::string>().c_str(),
                  c["value_m"].get<double>(), c["needed_m"].get<double>(),
                  c["ok"].get<bool>()                       ? ""
                  : c.value("crater_run_refuses", false) ? " (crater run refuses this unless --allow-small-target)"
                  : c.value("allowed_small", false)      ? " (allowed by run.allow_small_target)"
                                                         : "");
    out += line;
  }
  const auto& n = j["particles"];
  const auto& k = j["cost"];
  const bool over = n["total"].get<double>() > n["limit"].get<double>();
  std::snprintf(line, sizeof line,
                "particles (%s): %s%llu (%llu target, %llu of them wall, %llu projectile), about %.3g GB; limit "
                "%llu%s\n"
                "cost: time step ~%.3g s (%s steps), at most %lld steps to %.3g s%s, about %.3g s wall on 2 cores "
                "(%.2g us per particle-step)\n",
                j["model"].get<std::string>().c_str(), n["exact"].get<bool>() ? "" : "about ",
                n["total"].get<unsigned long long>(), n["target"].get<unsigned long long>(),
                n["wall"].get<unsigned long long>(), n["projectile"].get<unsigned long long>(),
                n["memory_bytes"].get<double>() / 1e9, n["limit"].get<unsigned long long>(),
                over ? " (crater run refuses this; raise it with --max-particles or run.max_particles)" : "",
                k["time_step_s"].get<double>(), k["time_steps"].get<std::string>().c_str(),
                k["steps_at_most"].get<long long>(), k["end_time_s"].get<double>(),
                k["auto_end"].get<bool>() ? " (auto end: usually fewer)" : "", k["wall_s_at_most"].get<double>(),
                1e6 * k["seconds_per_particle_step"].get<double>());
  out += line;
  const auto& e = k["expected"];
  std::string when;
  if (e["crater_formed_s"].get<double>() > 0.0) {
    std::snprintf(line, sizeof line,
                  "the crater formed by ~%.0f ms (0.8 sqrt(2 R / g), Melosh 1989), the automatic end at ~%.0f ms",
                  1e3 * e["crater_formed_s"].get<double>(), 1e3 * e["end_s"].get<double>());
  } else {
    std::snprintf(line, sizeof line, "to %.3g s", e["end_s"].get<double>());
  }
  when = line;
  std::snprintf(line, sizeof line, "expected: %s: about %s on one core, %s with 2 threads (%.2g us per particle-step)\n",
                when.c_str(), describeDuration(e["wall_s_one_core"].get<double>()).c_str(),
                describeDuration(e["wall_s_two_threads"].get<double>()).c_str(),
                1e6 * e["seconds_per_particle_step_one_core"].get<double>());
  out += line;
  const double per_fine = k.value("particles_per_fine_step", n["total"].get<double>());
  if (per_fine < 0.999 * n["total"].get<double>()) {
    std::snprintf(line, sizeof line,
                  "  (individual steps: the coarse particles' longer steps make that %.0f particle steps per fine "
                  "step, not %llu)\n",
                  per_fine, n["total"].get<unsigned long long>());
    out += line;
  }
  if (j.contains("geometry_auto")) out += "geometry auto: " + j["geometry_auto"].get<std::string>() + "\n";
  if (!j["alternatives"].empty()) out += "the same scene modelled otherwise:\n";
  for (const auto& a : j["alternatives"]) {
    std::snprintf(line, sizeof line, "  %-20s %8llu particles, expected %s on one core (at most %.3g s on 2): %s\n      (%s)\n",
                  a["model"].get<std::string>().c_str(), a["particles"].get<unsigned long long>(),
                  describeDuration(a["wall_s_expected_one_core"].get<double>()).c_str(),
                  a["wall_s_at_most"].get<double>(), a["agreement"].get<std::string>().c_str(),
                  a["set"].get<std::string>().c_str());
    out += line;
  }
  return out;
}

}  // namespace crater
