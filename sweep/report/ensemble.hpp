#pragma once
/// @file ensemble.hpp
/// @brief A point and its replicate members pooled (study.hpp, "replicates"): their mean,
/// spread and standard error, over the members that found a rim.
#include <string>
#include <vector>

#include "report/points.hpp"

namespace crater::sweep {

/// Mean, sample standard deviation, standard error of the mean, range (NaN where undefined).
struct Spread {
  double mean = NAN, sd = NAN, se = NAN, min = NAN, max = NAN;
};
/// Summed in the given order: the same table every time.
Spread spread(const std::vector<double>& v);

/// A point and its replicate members: the runs of the same "replicate_of" (a point without
/// replicates is a group of one).
struct EnsembleGroup {
  std::string label;  ///< its swept "field=value, ...", or the run's label when nothing is swept
  std::vector<const PointData*> members;
};
std::vector<EnsembleGroup> ensembleGroups(const std::vector<PointData>& pts);

/// What the reports take from a group's members. The crater figures are over the members that
/// found a rim (a crater that fills the target has none; its "rim" is the highest point
/// anywhere); the run figures over all members. A suspect member (its energy budget does not
/// close, or it drew on energy it never had: RunResult::warnings) is left out of the crater
/// and seismic figures and counted in `suspect`.
struct GroupStats {
  std::vector<double> R_cm, d_cm;
  Spread R, d, steps, wall, t_end_ms;
  Spread R_app, V_app;  ///< the apparent crater (crater_profile.hpp), over the members that have one
  /// The accelerometer's decay exponents (against distance / R_rim and in cm) and its peak at
  /// the rim, over the members that fitted them.
  Spread k_filtered, k_filtered_cm, a_rim_filtered;
  int found = 0, suspect = 0;
  double energy_error_max = 0.0;
};
GroupStats statsOf(const EnsembleGroup& g);

/// "mean ± se" of a spread (the mean alone for a group of one).
std::string meanSe(const Spread& s, const char* f = "%.3f");
/// How b differs from a: the change in percent and in standard errors of the difference, with
/// " *" where it is resolved at 2 sigma (|b - a| > 2 sqrt(se_a^2 + se_b^2)); "" without both
/// standard errors.
std::string difference(const Spread& a, const Spread& b);
bool resolvedAt2Sigma(const Spread& a, const Spread& b);

/// Speeds that differ by more than 1e-6 of their size: the replicates of one point, whose
/// speeds differ by k x 1e-12 m/s, are one speed, and a fit needs two.
size_t distinctSpeeds(std::vector<double> v);

}  // namespace crater::sweep
