// Behaviour + physics: `crater run` of the quartz scene of issue 2 (100 m/s polycarbonate
// cylinder, target radius 6 cm, h = 0.5 cm, 5 ms), in 3d and in rz, finishes, stays finite and
// closes its energy budget within 2%; the outputs carry the documented fields and diagnostics.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

namespace {
void expectQuickImpact(const std::string& scene) {
  const auto out = std::filesystem::temp_directory_path() / ("crater_impact_" + scene + std::to_string(::getpid()));
  const std::string cmd = std::string(CRATER_BIN) + " run " + CRATERLAB_SOURCE_DIR + "/scenes/" + scene +
                          ".json --out " + out.string() + " --quiet --threads 2";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(out / "result.json");
  const auto r = nlohmann::json::parse(in);
  std::printf("%s: R_rim %.4g m, d_c %.4g m, %zu particles, %ld steps, wall %.3g s, energy error %.3g%%\n",
              scene.c_str(), r["crater"]["rim_radius_m"].get<double>(), r["crater"]["depth_m"].get<double>(),
              r["run"]["particles"].get<size_t>(), r["run"]["steps"].get<long>(), r["run"]["wall_s"].get<double>(),
              100 * r["run"]["energy_error"].get<double>());
  std::printf("%s: core %.3g Pa, alpha %.3g, B %.3g, acceleration exponent %.3g\n", scene.c_str(),
              r["diagnostics"]["core_pressure"]["peak_pa"].get<double>(),
              r["diagnostics"]["attenuation"]["alpha"].get<double>(), r["diagnostics"]["attenuation"]["B"].get<double>(),
              r["diagnostics"]["peak_vertical_acceleration"]["fit"]["exponent"].get<double>());
  EXPECT_LT(r["run"]["energy_error"].get<double>(), 0.02);
  EXPECT_NEAR(r["run"]["t_end_s"].get<double>(), 0.005, 1e-12);
  EXPECT_TRUE(r["crater"]["rim_found"].get<bool>());
  const double R = r["crater"]["rim_radius_m"].get<double>();
  EXPECT_GT(R, 0.01);   // a crater wider than the projectile ...
  EXPECT_LT(R, 0.05);   // ... and inside the container
  // The apparent crater (the cavity below the pre-impact level) lies inside the rim crest, and
  // its volume is that of a cavity of its radius no deeper than d_c: between 0 and pi R^2 d_c.
  ASSERT_TRUE(r["crater"]["apparent_found"].get<bool>());
  const double Ra = r["crater"]["apparent_radius_m"].get<double>(), Va = r["crater"]["apparent_volume_m3"].get<double>();
  std::printf("%s: apparent radius %.4g m, volume %.4g m^3\n", scene.c_str(), Ra, Va);
  EXPECT_GT(Ra, 0.005);
  EXPECT_LT(Ra, R);
  EXPECT_GT(Va, 0.0);
  EXPECT_LT(Va, M_PI * Ra * Ra * r["crater"]["depth_m"].get<double>());
  for (const char* f : {"steps", "wall_s", "particles", "energy_error"}) EXPECT_TRUE(r["run"].contains(f)) << f;
  // energy.csv: finite rows, total column consistent.
  std::ifstream e(out / "energy.csv");
  std::string line;
  std::getline(e, line);
  EXPECT_EQ(line,
            "t_s,kinetic_J,internal_J,gravitational_J,boundary_work_J,total_J,projectile_kinetic_J,viscous_heat_J,"
            "deviatoric_work_J");
  int rows = 0;
  const bool rz = scene.find("_rz") != std::string::npos;
  double viscous = 0.0, internal_final = 0.0;  // the last row's viscous heat and internal energy
  while (std::getline(e, line)) {
    double v[9];
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", v, v + 1, v + 2, v + 3, v + 4, v + 5,
                          v + 6, v + 7, v + 8),
              9);
    for (double x : v) EXPECT_TRUE(std::isfinite(x));
    EXPECT_NEAR(v[1] + v[2] + v[3] + v[4], v[5], 1e-9 * std::abs(v[5]) + 1e-12);
    // The projectile's kinetic energy is part of the kinetic total.
    EXPECT_GE(v[6], 0.0);
    EXPECT_LE(v[6], v[1] * (1.0 + 1e-12));
    // In 3d every particle's viscous heating is >= 0 (test_energy_partition), so the sum only grows.
    if (!rz) {
      EXPECT_GE(v[7], viscous);
    }
    viscous = v[7];
    internal_final = v[2];
    ++rows;
  }
  EXPECT_GT(rows, 100);
  // By the end (5 ms) the impact energy is mostly internal energy. The artificial viscosity's part
  // of it is neither all nor none: 0.66 (3d) and 0.54 (rz) at h = r_p; the rest is the
  // deviatoric and pressure work.
  std::printf("%s: viscous heat %.3g J of internal energy %.3g J\n", scene.c_str(), viscous, internal_final);
  EXPECT_GT(viscous, 0.1 * internal_final);
  EXPECT_LT(viscous, 0.9 * internal_final);
  // result.json's energy section is energy.csv's last row over the impact energy.
  const auto& ef = r["energy"];
  EXPECT_NEAR(ef["viscous_heat_fraction"].get<double>() / ef["internal_fraction"].get<double>(),
              viscous / internal_final, 1e-9);
  EXPECT_GT(ef["internal_fraction"].get<double>(), 0.5);  // most of the impact is heat and strain by 5 ms
  // With the budget closed to 2%, kinetic and internal energy hold no more than the impact energy
  // and the little that gravity has released in 5 ms.
  EXPECT_LT(ef["internal_fraction"].get<double>() + ef["kinetic_fraction"].get<double>(), 1.05);
  EXPECT_TRUE(std::filesystem::exists(out / "profile.csv"));

  // crater_history.csv: a check every end_time / 100 (here without the automatic end), in time
  // order; the last, at the end time, is the crater of result.json. A check lands at the end of
  // the step (with individual steps: the cycle) that reaches its time, so within one longest step.
  const double longest_step = r["run"]["dt_max_s"].get<double>();
  std::ifstream hc(out / "crater_history.csv");
  std::getline(hc, line);
  // The first seven columns; the rest (the bed's share, the apparent crater, the fit's error,
  // the single-bin measure) follow.
  EXPECT_EQ(line.substr(0, line.find(",bed_kinetic_fraction")),
            "t_s,rim_radius_m,depth_m,rim_height_m,rim_found,target_kinetic_fraction,escaped_kinetic_fraction");
  std::vector<std::array<double, 7>> hist;
  while (std::getline(hc, line)) {
    std::array<double, 7> v{};
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6]), 7);
    EXPECT_GE(v[5], 0.0);
    EXPECT_LT(v[5], 1.0);  // the target never holds more than the impact energy as motion
    EXPECT_GE(v[6], 0.0);  // the escaped particles' share of it
    EXPECT_LE(v[6], v[5]);
    if (!hist.empty()) {
      EXPECT_NEAR(v[0] - hist.back()[0], 0.005 / 100, std::max(0.2 * 0.005 / 100, longest_step));
    }
    hist.push_back(v);
  }
  ASSERT_GE(hist.size(), 99u);
  EXPECT_NEAR(hist.back()[0], 0.005, 1e-12);
  EXPECT_NEAR(hist.back()[1], R, 1e-9);
  EXPECT_NEAR(hist.back()[2], r["crater"]["depth_m"].get<double>(), 1e-9);

  // Diagnostics (docs/model.md 6). The probes at 5 cm: the first motion is upward at 0.5 cm depth and
  // downward at 2.5 cm, as the reference study describes; the 7 and 9 cm probes lie outside
  // this 6 cm target and say so.
  const auto& d = r["diagnostics"];
  int inside = 0;
  for (const auto& p : d["probes"]) {
    if (!p["inside_target"].get<bool>()) continue;
    ++inside;
    EXPECT_NEAR(p["distance_m"].get<double>(), 0.05, 1e-12);
    EXPECT_EQ(p["first_motion"].get<std::string>(), p["depth_m"].get<double>() < 0.01 ? "up" : "down") << p.dump();
  }
  EXPECT_EQ(inside, 2);
  EXPECT_TRUE(std::filesystem::exists(out / "probes.csv"));
  // The core pressure is of the order of the impact pressure (1/2) rho c v: MPa, not Pa or GPa.
  const double core = d["core_pressure"]["peak_pa"].get<double>();
  EXPECT_GT(core, 1e6);
  EXPECT_LT(core, 1e9);
  EXPECT_TRUE(d["attenuation"]["arrived"].get<bool>());
  EXPECT_GT(d["attenuation"]["alpha"].get<double>(), 0.0);  // pressure falls with distance
  EXPECT_LT(d["peak_vertical_acceleration"]["fit"]["exponent"].get<double>(), 0.0);
  std::filesystem::remove_all(out);
}
}  // namespace

TEST(ImpactRun, QuartzScene3DClosesEnergyBudget) { expectQuickImpact("quick_quartz_3d"); }
// The same scene on the r-z half-plane: 114 ring particles instead of 2,247 (issue 3).
TEST(ImpactRun, QuartzSceneRZClosesEnergyBudget) { expectQuickImpact("quick_quartz_rz"); }

TEST(CraterCli, SoundSpeedMatchesTheGranularLaw) {
  const std::string cmd = std::string(CRATER_BIN) + " sound-speed --material quartz --pressure 1e5 --json";
  FILE* p = popen(cmd.c_str(), "r");
  char buf[1024] = {0};
  ASSERT_TRUE(fgets(buf, sizeof buf, p));
  ASSERT_EQ(pclose(p), 0);
  const auto j = nlohmann::json::parse(buf);
  // V_p^2 rho = K + 4/3 G = (1 + 0.8) K at nu_t = 0.25; K = rho dP/drho.
  EXPECT_NEAR(j["vp_m_s"].get<double>() / j["vs_m_s"].get<double>(), std::sqrt(1.8 / 0.6), 1e-9);
  EXPECT_GT(j["vp_m_s"].get<double>(), 300.0);
  EXPECT_LT(j["vp_m_s"].get<double>(), 1000.0);
}

TEST(AutoEnd, StopsWhenNothingChangesAndSaysWhy) {
  // An unstruck target: no crater and no motion, so the automatic end (run.auto_end) finds it
  // formed after ten unchanged checks of end_time / 100 and stops it ten checks later, long
  // before the end time, and says why.
  const auto dir = std::filesystem::temp_directory_path() / ("crater_autoend_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scene.json") << R"({ "geometry": "3d", "projectile": null,
    "target": { "shape": "hemisphere", "radius": 0.03, "material": "quartz" },
    "resolution": { "h": 0.005 }, "run": { "end_time": 0.05, "auto_end": true } })";
  const std::string cmd = std::string(CRATER_BIN) + " run " + (dir / "scene.json").string() + " --out " +
                          (dir / "out").string() + " --quiet --threads 1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  std::ifstream in(dir / "out" / "result.json");
  const auto r = nlohmann::json::parse(in);
  EXPECT_EQ(r["run"]["stop_reason"].get<std::string>(), "crater_stopped_growing");
  EXPECT_NEAR(r["run"]["t_end_s"].get<double>(), 21 * 0.0005, 0.0006);  // 21 checks of end_time / 100
  EXPECT_NEAR(r["run"]["auto_end"]["formed_s"].get<double>(), 11 * 0.0005, 0.0006);
  EXPECT_GE(r["run"]["auto_end"]["stable_checks"].get<int>(), 10);
  // Its history holds every check up to the stop, none with a rim: the highest bump of a flat
  // target is the settling's round-off (nanometres), no crater rim.
  EXPECT_FALSE(r["crater"]["rim_found"].get<bool>());
  EXPECT_FALSE(r["crater"]["apparent_found"].get<bool>());
  std::ifstream hc(dir / "out" / "crater_history.csv");
  std::string line;
  std::getline(hc, line);
  int rows = 0, rims = 0;
  double t_last = 0.0;
  for (; std::getline(hc, line); ++rows) {
    double t, R, d, H, found, ke;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &t, &R, &d, &H, &found, &ke), 6);
    rims += found > 0.5;
    EXPECT_LT(H, 1e-6) << "at t = " << t;
    t_last = t;
  }
  EXPECT_EQ(rows, int(std::lround(r["run"]["t_end_s"].get<double>() / 0.0005)));
  EXPECT_NEAR(t_last, r["run"]["t_end_s"].get<double>(), 1e-8 * t_last);  // 9 digits in the CSV
  EXPECT_EQ(rims, 0);
  std::filesystem::remove_all(dir);
}
