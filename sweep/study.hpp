#pragma once
/// @file study.hpp
/// @brief A study file: a base scene and blocks of axes over scene fields, expanded into
/// distinct points, each identified by the hash of its canonical scene.
///
/// {
///   "name": "porosity_poisson",            // [A-Za-z0-9_.-]+, names the work folder
///   "description": "...",                  // optional
///   "base": "../scenes/x.json" | { scene }, // a path is relative to the study file
///   "set": { "run.end_time": 0.1 },         // optional: fields applied to every point
///   "blocks": [                              // a union of blocks (or "grid"/"zip" at top level)
///     { "grid": { "target.porosity": [0.3, 0.4, 0.5] },     // cartesian product
///       "zip":  { "projectile.speed": [100, 200], "run.end_time": [0.3, 0.2] },  // lock-step
///       "set":  { "target.poisson": 0.25 } }                 // fields fixed in this block
///   ],
///   "replicates": 8 | { "count": 8, "jitter": 0.05 }
///               | { "count": 8, "field": "projectile.speed", "step": 1e-12 },
///                                            // optional, also per block: each point N times
///   "max_attempts": 3,                       // failed attempts before a point is left failed
///   "max_points": 100000                     // more points are refused before expanding
/// }
///
/// Replicates, "jitter" kind (the default): every member starts from the lattice jittered by
/// `jitter` x h (resolution.jitter; the scene's own when it gives one), member k with
/// resolution.seed = k, so each member's sand is packed differently in every particle. "field"
/// kind (`field` or `step` given): member k has `field` raised by k x `step`, another round-off
/// history of the same scene; member 0 is then the point itself. A single perturbed body's
/// round-off understates the scatter between builds several-fold (docs/validation.md,
/// replicates). `sweep report --table ensemble` gives each point's members' mean, spread and
/// standard error.
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

namespace crater::sweep {

struct Axis {
  std::string field;                 ///< dotted scene path
  std::vector<nlohmann::json> values;
};

/// Perturbed copies of each point (see the file comment).
struct Replicates {
  int count = 1;
  enum class Kind { Jitter, Field } kind = Kind::Jitter;
  /// Jitter kind: the lattice jitter in units of h (docs/validation.md measures the scatter it
  /// gives against the scatter between builds).
  double jitter = kDefaultJitter;
  static constexpr double kDefaultJitter = 0.05;
  std::string field = "projectile.speed";
  double step = 1e-12;  ///< field kind: about 70 ulps of a 100 m/s speed
};

struct Block {
  std::vector<Axis> grid, zip;
  nlohmann::json set = nlohmann::json::object();
  bool has_replicates = false;  ///< the block's own replicates replace the study's
  Replicates replicates;
};

struct StudySpec {
  std::string file;                  ///< the study file as given
  std::string name, description;
  nlohmann::json base;               ///< base scene, the study's "set" applied
  nlohmann::json set = nlohmann::json::object();
  std::vector<std::string> overrides;  ///< command-line --set, in order
  std::vector<Block> blocks;
  int max_attempts = 3;
  long max_points = 100000;          ///< more points (before dedup) are refused before expanding
  Replicates replicates;             ///< the study's; a block may give its own
  nlohmann::json source;             ///< the file's JSON

  /// The swept fields of all blocks, in order of first appearance.
  std::vector<std::string> axisFields() const;
  /// The points the blocks make, replicates included, before duplicates are merged.
  double pointCount() const;
  /// True when some block runs its points more than once.
  bool hasReplicates() const;
  /// Canonical text of the command-line overrides ("" when none): with the name, the study's key.
  std::string variant() const;
};

struct StudyPoint {
  std::string id;                    ///< 16 hex digits: FNV-1a 64 of the canonical scene text
  nlohmann::json scene;              ///< canonical scene (Scene::resolved())
  nlohmann::json coords = nlohmann::json::object();  ///< swept field -> value; with replicates also
                                                     ///< "replicate": k and "replicate_of": member 0's id
  int block = 0;
};

/// Read and check a study file; every problem is a one-line crater::SceneError naming the file
/// and the field.
StudySpec loadStudy(const std::string& file, const std::vector<std::string>& overrides = {});
/// All distinct points, in order of first appearance; a point in several blocks appears once.
/// Validates every point's scene (a bad value names the block, axis and value).
std::vector<StudyPoint> expandStudy(const StudySpec& s);
/// 16 hex digits of FNV-1a 64 over `text`.
std::string hashText(const std::string& text);
/// A point's id: the hash of its resolved scene without run.allow_small_target.
std::string pointId(const nlohmann::json& resolved_scene);

}  // namespace crater::sweep
