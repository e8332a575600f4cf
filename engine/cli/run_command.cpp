/// @file run_command.cpp
/// @brief `crater run`: one scene, its outputs in a folder.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <thread>

#include "cli/commands.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "run/simulation.hpp"
#include "scene/crater_plan.hpp"
#include "util/config_reader.hpp"
#include "version.hpp"

namespace crater::cli {

namespace fs = std::filesystem;

namespace {

/// An exclusive lock on the output folder for the life of the process, so that two engines
/// never write one run (a re-run driver, a resubmitted SLURM task). Released by the kernel
/// when the process ends, however it ends. Returns 0, or the exit status after a message.
int lockOutputFolder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw SceneError("--out " + dir + ": cannot create the output folder (" + ec.message() + ")");
  const int fd = ::open((fs::path(dir) / ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw SceneError("--out " + dir + ": cannot write in the output folder (" + std::strerror(errno) + ")");
  if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return 0;  // fd stays open on purpose
  std::fprintf(stderr, "crater: error: --out %s: another crater run is using this folder\n", dir.c_str());
  return 3;
}

/// What --resume finds in the folder: 0 to run (resuming a checkpoint of this scene, or fresh),
/// 1 when the run is already finished; a result or checkpoint of another scene is refused.
int resumeState(const RunOptions& o, const Scene& s) {
  const fs::path out(o.out);
  const std::string key = s.resolved().dump();
  if (fs::exists(out / "result.json")) {
    nlohmann::json r;
    try {
      r = nlohmann::json::parse(readFile((out / "result.json").string()));
    } catch (const nlohmann::json::exception&) {
      throw SceneError("--resume: " + (out / "result.json").string() +
                       " is damaged; remove it (or the folder) to run the scene again");
    }
    if (!r.contains("scene") || r["scene"].dump() != key)
      throw SceneError("--resume: " + o.out + " holds the finished result of another scene; give another --out or "
                       "remove the folder");
    return 1;
  }
  const std::string ckpt = (out / "checkpoint.bin").string();
  const CheckpointOwner owner = checkpointOwner(ckpt);
  if (!owner.scene_key.empty() && owner.scene_key != key)
    throw SceneError("--resume: " + ckpt + " belongs to another scene; give another --out or remove the folder");
  if (!owner.commit.empty() && owner.commit != kCommit && !o.quiet)
    std::fprintf(stderr, "crater: note: %s is of engine build %s, not %s: the run starts again\n", ckpt.c_str(),
                 owner.commit.c_str(), kCommit);
  return 0;
}

/// A fresh run replaces every output of an earlier one (a snapshot of another run must not stay
/// beside the new result); other files (scene.json, engine.log of the sweep) stay.
void clearOutputs(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    const bool output = n == "result.json" || n == "checkpoint.bin" || n == "profile.csv" || n == "energy.csv" ||
                        n == "crater_history.csv" || n == "profile_history.csv" || n == "probes.csv" || n == "peak_acceleration.csv" ||
                        n == "attenuation.csv" || (n.rfind("snapshot_", 0) == 0 && e.path().extension() == ".vtu");
    if (output) fs::remove(e.path());
  }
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

/// A run expected to take more than an hour says so before it starts: on one core if it was
/// given one thread, else the plan's 2-thread figure (0 threads: the machine's cores).
void noteCost(const Scene& s, int threads) {
  const nlohmann::json plan = planScene(s);
  const auto& e = plan["cost"]["expected"];
  const int t = threads > 0 ? threads : int(std::thread::hardware_concurrency());
  const double wall = e[t > 1 ? "wall_s_two_threads" : "wall_s_one_core"].get<double>();
  if (wall < 3600.0) return;
  std::fprintf(stderr,
               "crater: note: %llu particles: expected about %s %s (at most %.3g h on 2 cores; crater plan shows the "
               "estimate and cheaper models of the scene)\n",
               plan["particles"]["total"].get<unsigned long long>(), describeDuration(wall).c_str(),
               t > 1 ? "with 2 threads" : "on one core", plan["cost"]["wall_s_at_most"].get<double>() / 3600.0);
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
  c->add_option("--max-particles", o.max_particles,
                "run a scene of more particles than half of this machine's memory holds (same as --set "
                "run.max_particles=N)")
      ->check(CLI::Range(1.0, 1e15));
  c->add_flag("--resume", o.resume,
              "continue from OUT/checkpoint.bin if it belongs to this scene (bit-identical to an uninterrupted run)");
}

int runRun(const RunOptions& o) {
  Scene s = loadScene(o.scene, sceneOverrides(o.set, o.allow_small_target, o.max_particles));
  if (const int rc = lockOutputFolder(o.out)) return rc;
  if (o.resume && resumeState(o, s) == 1) {
    if (!o.quiet) std::printf("%s: already finished (result.json present)\n", o.out.c_str());
    return 0;
  }
  if (!o.resume || !fs::exists(fs::path(o.out) / "checkpoint.bin")) clearOutputs(o.out);
  warnCoarseProjectile(s);
  if (!o.quiet) noteCost(s, o.threads);
  Simulation sim(std::move(s));
  crater::RunOptions ro;
  ro.out_dir = o.out;
  ro.threads = o.threads;
  ro.progress = !o.quiet;
  ro.resume = o.resume;
  const RunResult res = sim.run(ro);
  // Not only on a terminal: the sweep's engine.log keeps them (and the sweep reads result.json).
  for (const auto& w : res.run.warnings) std::fprintf(stderr, "crater: warning: %s\n", w.c_str());
  if (o.quiet) return 0;
  if (res.crater.found)
    std::printf("R_rim = %.4g m, d_c = %.4g m, ", res.crater.rim_radius, res.crater.depth);
  else
    std::printf("no crater rim found, ");
  std::printf("%zu particles, %ld steps, %.3g s wall, energy error %.3g%%\n", res.run.particles, res.run.steps,
              res.run.wall_s, 100.0 * res.run.energy_error);
  return 0;
}

}  // namespace crater::cli
