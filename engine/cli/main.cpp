/// @file main.cpp
/// @brief The `crater` command: run one scene, plan one, or print granular sound speeds.
#include <CLI/CLI.hpp>
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "util/config_reader.hpp"
#include "scene/crater_plan.hpp"
#include "run/simulation.hpp"

using namespace crater;

namespace {

struct RunArgs {
  std::string scene, out;
  int threads = 0;
  std::vector<std::string> set;
  bool quiet = false;
  bool resume = false;
  bool allow_small_target = false;
  bool json = false;  // plan only
};

struct SoundArgs {
  std::string material;
  double porosity = 0.4, poisson = 0.25, pressure = 0.0;
  bool json = false;
};

/// An exclusive lock on the output folder for the life of the process, so that two engines
/// never write one run (a re-run driver, a resubmitted SLURM task). Released by the kernel
/// when the process ends, however it ends.
bool lockOutputFolder(const std::string& dir) {
  std::filesystem::create_directories(dir);
  const int fd = ::open((std::filesystem::path(dir) / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  return fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0;  // fd stays open on purpose
}

std::vector<std::string> overrides(const RunArgs& a) {
  std::vector<std::string> set = a.set;
  if (a.allow_small_target) set.push_back("run.allow_small_target=true");
  return set;
}

int planCommand(const RunArgs& a) {
  // A target too small for the predicted crater is planned anyway (that is what the plan is
  // for); the plan says that `crater run` would refuse it.
  Scene s;
  bool refused = false;
  try {
    s = loadScene(a.scene, overrides(a));
  } catch (const SceneError&) {
    auto set = overrides(a);
    set.push_back("run.allow_small_target=true");
    s = loadScene(a.scene, set);  // any other error propagates
    refused = true;
  }
  nlohmann::json plan = planScene(s);
  plan["checks"][0]["crater_run_refuses"] = refused;
  if (a.json)
    std::cout << plan.dump(2) << "\n";
  else
    std::cout << a.scene << ":\n" << describePlan(plan);
  return 0;
}

int runScene(const RunArgs& a) {
  Scene s = loadScene(a.scene, overrides(a));
  if (!lockOutputFolder(a.out)) {
    std::fprintf(stderr, "crater: error: --out %s: another crater run is using this folder\n", a.out.c_str());
    return 3;
  }
  if (a.resume && std::filesystem::exists(std::filesystem::path(a.out) / "result.json")) {
    if (!a.quiet) std::printf("%s: already finished (result.json present)\n", a.out.c_str());
    return 0;
  }
  if (s.projectile.present && s.h >= s.projectile.radius)
    std::fprintf(stderr,
                 "crater: warning: resolution.h = %g m is not below projectile.radius = %g m: the crater radius does "
                 "not converge at this resolution (MODEL.md 8)%s\n",
                 s.h, s.projectile.radius,
                 s.projectile.angle_deg != 90.0 && s.kernel_correction && s.correct_projectile
                     ? "; an oblique projectile this coarse, with numerics.kernel_correction = true, makes energy "
                       "(docs/validation.md)"
                     : "");
  Simulation sim(std::move(s));
  RunOptions o;
  o.out_dir = a.out;
  o.threads = a.threads;
  o.progress = !a.quiet;
  o.resume = a.resume;
  const auto res = sim.run(o);
  // Motion that drew on energy the run never had (Simulation::energyDeficit), beyond what the
  // budget's own error can hide, is an instability: the crater of such a run is not physics.
  const double deficit = res["run"]["internal_energy_deficit"].get<double>();
  if (deficit > res["run"]["energy_error"].get<double>())
    std::fprintf(stderr,
                 "crater: warning: the internal energy fell %.3g%% of the impact energy below the stored elastic "
                 "energy (run.internal_energy_deficit): the kinetic energy came from a numerical instability, not "
                 "from the impact; do not use this crater (seen in oblique impacts with the corrected gradient in "
                 "the projectile's stress rate, numerics.kernel_correction = true; docs/validation.md)\n",
                 100.0 * deficit);
  if (!a.quiet)
    std::printf("R_rim = %.4g m, d_c = %.4g m, %ld particles, %ld steps, %.3g s wall, energy error %.3g%%\n",
                res["crater"]["rim_radius_m"].get<double>(), res["crater"]["depth_m"].get<double>(),
                long(res["run"]["particles"].get<size_t>()), res["run"]["steps"].get<long>(),
                res["run"]["wall_s"].get<double>(), 100.0 * res["run"]["energy_error"].get<double>());
  return 0;
}

int soundSpeed(const SoundArgs& a) {
  const MaterialLibrary lib = MaterialLibrary::builtin();
  nlohmann::json given = nlohmann::json::object();
  given["porosity"] = a.porosity;
  given["poisson"] = a.poisson;
  given["pressure"] = a.pressure;
  ObjectReader check(given, "");
  check.number("porosity", 0.0, 1.0, true);
  check.number("poisson", -1.0, 0.5, true, true);
  check.number("pressure", 0.0, 1e12);
  const Material m = lib.resolve(a.material, a.porosity, a.poisson, "--material");
  double vp, vs, rho;
  if (m.kind == MaterialKind::Granular) {
    vp = m.granular.vp(a.pressure);
    vs = m.granular.vs(a.pressure);
    rho = m.granular.density(a.pressure);
  } else {
    vp = m.elastic.vp();
    vs = m.elastic.vs();
    rho = m.elastic.density(a.pressure);
  }
  if (a.json) {
    std::cout << nlohmann::json{{"material", m.name}, {"porosity", a.porosity}, {"poisson", a.poisson},
                                {"pressure_pa", a.pressure}, {"density_kg_m3", rho}, {"vp_m_s", vp}, {"vs_m_s", vs}}
                     .dump()
              << "\n";
  } else {
    std::printf("%s at P = %g Pa (porosity %g, Poisson %g): rho = %.6g kg/m^3, V_p = %.6g m/s, V_s = %.6g m/s\n",
                m.name.c_str(), a.pressure, a.porosity, a.poisson, rho, vp, vs);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"crater: elastic-plastic SPH impacts into sand"};
  app.require_subcommand(1);
  RunArgs ra;
  auto* run = app.add_subcommand("run", "run one scene");
  run->add_option("scene", ra.scene, "scene file (JSON)")->required()->check(CLI::ExistingFile);
  run->add_option("--out", ra.out, "output folder")->required();
  run->add_option("--threads", ra.threads, "OpenMP threads (0: default)")->check(CLI::Range(0, 1024));
  run->add_option("--set", ra.set, "override a scene field: FIELD.PATH=VALUE (repeatable)")->allow_extra_args(false);
  run->add_flag("--quiet", ra.quiet, "no progress line or summary");
  run->add_flag("--allow-small-target", ra.allow_small_target,
                "run a target below 1.5 x the predicted crater radius (same as --set run.allow_small_target=true)");
  run->add_flag("--resume", ra.resume,
                "continue from OUT/checkpoint.bin if it belongs to this scene (bit-identical to an uninterrupted run)");
  RunArgs pa;
  auto* plan = app.add_subcommand("plan", "predicted crater, target-size and resolution checks, particles and cost");
  plan->add_option("scene", pa.scene, "scene file (JSON)")->required()->check(CLI::ExistingFile);
  plan->add_option("--set", pa.set, "override a scene field: FIELD.PATH=VALUE (repeatable)")->allow_extra_args(false);
  plan->add_flag("--allow-small-target", pa.allow_small_target, "plan a target below 1.5 x the predicted crater");
  plan->add_flag("--json", pa.json, "print JSON");
  SoundArgs sa;
  auto* snd = app.add_subcommand("sound-speed", "V_p and V_s of the granular law at a pressure");
  snd->add_option("--material", sa.material, "material name")->required();
  snd->add_option("--porosity", sa.porosity, "porosity, [0, 1)");
  snd->add_option("--poisson", sa.poisson, "target Poisson ratio, (-1, 0.5)");
  snd->add_option("--pressure", sa.pressure, "pressure [Pa], >= 0")->required();
  snd->add_flag("--json", sa.json, "print JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (*run) return runScene(ra);
    if (*plan) return planCommand(pa);
    if (*snd) return soundSpeed(sa);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "crater: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "crater: failed: %s\n", e.what());
    return 1;
  }
  return 0;
}
