#pragma once
/// @file workdir.hpp
/// @brief Where a study's results live: DIR/results.sqlite, DIR/points/<id>/ (scene.json and
/// the engine's outputs), DIR/slurm/ (array lists, scripts, logs), DIR/driver.lock.
#include <string>

namespace crater::sweep {

class Workdir {
 public:
  /// `dir` empty: a folder beside the study file, named after the study.
  Workdir(const std::string& dir, const std::string& study_file, const std::string& study_name);
  const std::string& root() const { return root_; }
  std::string database() const { return root_ + "/results.sqlite"; }
  std::string pointDir(const std::string& id) const { return root_ + "/points/" + id; }
  std::string slurmDir() const { return root_ + "/slurm"; }
  /// Hold DIR/driver.lock for the life of the process: one driver per work folder. False when
  /// another live process holds it.
  bool lockDriver();
  /// True when some live process holds the driver lock (sweep status uses it to tell a running
  /// point from one whose driver was killed).
  bool driverAlive() const;

 private:
  std::string root_;
  int lock_fd_ = -1;
};

}  // namespace crater::sweep
