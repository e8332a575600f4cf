/// @file throughput.cpp
/// @brief Throughput of the engine's right-hand side on a 3d lattice block: particle updates and
/// pair interactions per second, with the neighbour count. Two blocks:
///  - granular: pre-compressed quartz sand (the engine's real workload), default 37^3 = 50,653;
///  - elastic: the PySPH peer box of ../shared/bench/pysph/box3d.py (E = 1e7 Pa, nu = 0.3975,
///    rho = 1, the same initial velocity field), for a side-by-side comparison.
/// Prints one BENCHJSON line per block.
#include <CLI/CLI.hpp>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "materials/material_library.hpp"
#include "sph/integrator.hpp"

using namespace crater;

int main(int argc, char** argv) {
  CLI::App app{"engine throughput on a 3d block"};
  std::string block = "granular";
  int nx = 37, steps = 20, threads = 0;
  double support = 2.0;
  app.add_option("--block", block, "granular | elastic")->check(CLI::IsMember({"granular", "elastic"}));
  app.add_option("--nx", nx, "particles per side")->check(CLI::Range(4, 400));
  app.add_option("--steps", steps, "timed steps (2 right-hand-side evaluations each)")->check(CLI::Range(1, 100000));
  app.add_option("--support", support, "kernel cut-off in units of h = spacing")->check(CLI::Range(1.0, 5.0));
  app.add_option("--threads", threads, "OpenMP threads (0: default)");
  CLI11_PARSE(app, argc, argv);
  if (threads > 0) omp_set_num_threads(threads);

  const double L = 0.02, h = L / nx;
  Material m;
  Particles P;
  if (block == "elastic") {
    const double E = 1e7, nu = 0.3975;
    m.name = "pysph_box";
    m.kind = MaterialKind::Elastic;
    m.elastic = LinearElastic{1.0, E / (3 * (1 - 2 * nu)), E / (2 * (1 + nu))};
    m.vm.Y = 1e30;
  } else {
    m = MaterialLibrary::builtin().resolve("quartz", 0.4, 0.25, "bench");
  }
  const double rho = block == "elastic" ? 1.0 : m.granular.density(1e5);
  const double cs = block == "elastic" ? m.elastic.bulk_sound_speed() : m.granular.bulk_sound_speed(1e5, rho);
  for (int k = 0; k < nx; ++k)
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec3 x = h * Vec3(i + 0.5, j + 0.5, k + 0.5);
        // The PySPH box's velocity field (box3d.py), v0 = 0.01 c.
        const double v0 = 0.01 * cs, tp = 2 * M_PI / L;
        const Vec3 v(v0 * (std::sin(tp * x.y()) - (x.x() - L / 2) / L), v0 * (std::sin(tp * x.z()) - (x.y() - L / 2) / L),
                     v0 * (std::sin(tp * x.x()) - (x.z() - L / 2) / L));
        P.add(x, v, rho, rho * h * h * h, 0, false, kTarget);
      }
  SolverConfig cfg;
  cfg.h = h;
  cfg.support = support;
  cfg.gravity = 0.0;
  RateEvaluator ev(cfg, {m});
  Integrator integ;
  integ.step(P, ev, 1.0);  // warm-up (allocation, first neighbour list)
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) integ.step(P, ev, 1.0);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double nb = 0.0;
  for (int c : ev.neighbourCounts()) nb += c;
  const double n = double(P.size());
  const double evals = 2.0 * steps;
  nlohmann::json j = {{"block", block},
                      {"nparticles", P.size()},
                      {"support_h", support},
                      {"threads", omp_get_max_threads()},
                      {"steps", steps},
                      {"rhs_evals_per_step", 2},
                      {"mean_neighbours_incl_self", nb / n + 1.0},
                      {"s_per_rhs_eval", sec / evals},
                      {"us_per_rhs_eval_per_particle", 1e6 * sec / evals / n},
                      {"particle_updates_per_s", n * evals / sec},
                      {"particle_steps_per_s", n * steps / sec},
                      {"pair_interactions_per_s", (nb + n) * evals / sec},
                      {"neighbour_list_rebuilds", ev.rebuilds()}};
  std::printf("BENCHJSON %s\n", j.dump().c_str());
  return 0;
}
