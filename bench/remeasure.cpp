/// @file remeasure.cpp
/// @brief The crater of finished runs measured again from their profile.csv with this build's
/// rules (measure/crater_profile.hpp): to compare a measure across runs made before it changed,
/// at each run's own end. Prints one CSV row per run folder: R_rim, its error, located, d_c,
/// the apparent radius and volume, and the single-bin R_rim and d_c.
/// Usage: bench_remeasure DIR [DIR ...]   (docs/validation.md, replicates)
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "measure/crater_profile.hpp"

using namespace crater;

namespace {
/// profile.csv's final and initial surfaces (r_m, z_surface_m, z_initial_m).
bool readProfiles(const std::string& file, SurfaceProfile& fin, SurfaceProfile& ini) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return false;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string r, z, z0;
    if (!std::getline(row, r, ',') || !std::getline(row, z, ',') || !std::getline(row, z0, ',')) return false;
    for (SurfaceProfile* p : {&fin, &ini}) p->r.push_back(std::stod(r));
    fin.z.push_back(std::stod(z));
    ini.z.push_back(std::stod(z0));
  }
  if (fin.r.size() < 2) return false;
  fin.bin = ini.bin = fin.r[1] - fin.r[0];
  return true;
}
}  // namespace

int main(int argc, char** argv) {
  std::printf("run,R_rim_cm,R_rim_se_cm,rim_located,d_c_cm,R_app_cm,V_app_cm3,R_rim_bin_cm,d_c_bin_cm\n");
  for (int k = 1; k < argc; ++k) {
    SurfaceProfile fin, ini;
    if (!readProfiles(std::string(argv[k]) + "/profile.csv", fin, ini)) {
      std::fprintf(stderr, "bench_remeasure: %s/profile.csv: not a profile\n", argv[k]);
      return 2;
    }
    const CraterMetrics m = measureCrater(ini, fin);
    std::printf("%s,%.4f,%.4f,%d,%.4f,%.4f,%.3f,%.4f,%.4f\n", argv[k], 100 * m.rim_radius, 100 * m.rim_radius_se,
                int(m.rim_located), 100 * m.depth, 100 * m.apparent_radius, 1e6 * m.apparent_volume,
                100 * m.rim_radius_bin, 100 * m.depth_bin);
  }
  return 0;
}
