/// @file run_command.cpp
/// @brief `crater run`: one scene, its outputs in a folder.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "cli/commands.hpp"
#include "run/simulation.hpp"

namespace crater::cli {

namespace {

/// An exclusive lock on the output folder for the life of the process, so that two engines
/// never write one run (a re-run driver, a resubmitted SLURM task). Released by the kernel
/// when the process ends, however it ends.
bool lockOutputFolder(const std::string& dir) {
  std::filesystem::create_directories(dir);
  const int fd = ::open((std::filesystem::path(dir) / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  return fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0;  // fd stays open on purpose
}

void warnCoarseProjectile(const Scene& s) {
  if (!s.projectile.present || s.h < s.projectile.radius) return;
  std::fprintf(stderr,
               "crater: warning: resolution.h = %g m is not below projectile.radius = %g m: the crater radius does "
               "not converge at this resolution (docs/model.md 8)%s\n",
               s.h, s.projectile.radius,
               s.projectile.angle_deg != 90.0 && s.kernel_correction && s.correct_projectile
                   ? "; an oblique projectile this coarse, with numerics.kernel_correction = true, makes energy "
                     "(docs/validation.md)"
                   : "");
}

}  // namespace

void setupRun(CLI::App& app, RunOptions& o) {
  auto* c = app.add_subcommand("run", "run one scene");
  c->add_option("scene", o.scene, "scene file (JSON)")->required()->check(CLI::ExistingFile);
  c->add_option("--out", o.out, "output folder")->required();
  c->add_option("--threads", o.threads, "OpenMP threads (0: default)")->check(CLI::Range(0, 1024));
  c->add_option("--set", o.set, "override a scene field: FIELD.PATH=VALUE (repeatable)")->allow_extra_args(false);
  c->add_flag("--quiet", o.quiet, "no progress line or summary");
  c->add_flag("--allow-small-target", o.allow_small_target,
              "run a target below 1.5 x the predicted crater radius (same as --set run.allow_small_target=true)");
  c->add_flag("--resume", o.resume,
              "continue from OUT/checkpoint.bin if it belongs to this scene (bit-identical to an uninterrupted run)");
}

int runRun(const RunOptions& o) {
  Scene s = loadScene(o.scene, sceneOverrides(o.set, o.allow_small_target));
  if (!lockOutputFolder(o.out)) {
    std::fprintf(stderr, "crater: error: --out %s: another crater run is using this folder\n", o.out.c_str());
    return 3;
  }
  if (o.resume && std::filesystem::exists(std::filesystem::path(o.out) / "result.json")) {
    if (!o.quiet) std::printf("%s: already finished (result.json present)\n", o.out.c_str());
    return 0;
  }
  warnCoarseProjectile(s);
  Simulation sim(std::move(s));
  crater::RunOptions ro;
  ro.out_dir = o.out;
  ro.threads = o.threads;
  ro.progress = !o.quiet;
  ro.resume = o.resume;
  const RunResult res = sim.run(ro);
  if (res.drewOnMissingEnergy())
    std::fprintf(stderr,
                 "crater: warning: the internal energy fell %.3g%% of the impact energy below the stored elastic "
                 "energy (run.internal_energy_deficit): the kinetic energy came from a numerical instability, not "
                 "from the impact; do not use this crater (seen in oblique impacts with the corrected gradient in "
                 "the projectile's stress rate, numerics.kernel_correction = true; docs/validation.md)\n",
                 100.0 * res.run.internal_energy_deficit);
  if (!o.quiet)
    std::printf("R_rim = %.4g m, d_c = %.4g m, %zu particles, %ld steps, %.3g s wall, energy error %.3g%%\n",
                res.crater.rim_radius, res.crater.depth, res.run.particles, res.run.steps, res.run.wall_s,
                100.0 * res.run.energy_error);
  return 0;
}

}  // namespace crater::cli
