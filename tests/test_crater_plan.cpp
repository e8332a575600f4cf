// Unit + behaviour: crater planning (issue 3). The predicted radius is the pi-scaling law of
// docs/model.md 7 with the material's exponent; "radius": "auto" gives 1.5 x that (docs/model.md 8);
// a smaller target is refused unless allowed; the plan counts the particles the run builds and
// lists the other models of the same scene (rz, the quarter, the half of an oblique impact).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "util/config_reader.hpp"
#include "measure/crater_history.hpp"
#include "scene/crater_plan.hpp"
#include "scene/particle_count.hpp"
#include "scene/setup.hpp"
#include "run/simulation.hpp"
#include "test_support.hpp"

using namespace crater;

namespace {
nlohmann::json referenceQuartz() {
  auto j = testutil::smallImpactScene(0.15, 0.005, 0.005);
  j["run"].erase("allow_small_target");
  return j;
}
}  // namespace

TEST(CraterPlan, PredictionIsThePiScalingLawWithTheExperimentalExponent) {
  const CraterPrediction p = predictCrater(parseScene(referenceQuartz()));
  ASSERT_TRUE(p.known) << p.why_unknown;
  // docs/model.md 3, 4, 7: quartz a = -0.18, rho_t = 2200 (1 - 0.4), polycarbonate cylinder 1 cm x 1 cm.
  const double a = -0.18, mu = -2 * a / (1 + a), b = (2 + mu - 2.0) / (3 * (2 + mu));
  const double rho_t = 2200 * 0.6, m_p = 1200 * M_PI * 0.005 * 0.005 * 0.01;
  const double R = p.C0 * std::pow(9.8 * 0.005 / 1e4, a) * std::pow(rho_t / 1200, b) * std::cbrt(m_p / rho_t);
  EXPECT_DOUBLE_EQ(p.a, a);
  EXPECT_NEAR(p.b, mu / (3 * (2 + mu)), 1e-15);
  EXPECT_NEAR(p.rho_t, rho_t, 1e-9);
  EXPECT_NEAR(p.radius, R, 1e-12);
  // Faster impacts make larger craters: R ~ v^(-2a).
  auto fast = referenceQuartz();
  fast["projectile"]["speed"] = 200.0;
  EXPECT_NEAR(predictCrater(parseScene(fast)).radius / p.radius, std::pow(2.0, -2 * a), 1e-12);
}

TEST(CraterPlan, AutoRadiusIsOneAndAHalfCratersRoundedUp) {
  auto j = referenceQuartz();
  j["target"]["radius"] = "auto";
  const Scene s = parseScene(j);
  const double R = predictCrater(s).radius;
  EXPECT_GE(s.target.radius, 1.5 * R);
  EXPECT_LT(s.target.radius, 1.5 * R + 0.005);
  EXPECT_NEAR(std::fmod(s.target.radius + 1e-12, 0.005), 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.target.depth, s.target.radius);
  EXPECT_DOUBLE_EQ(s.resolved()["target"]["radius"].get<double>(), s.target.radius);  // the run sees the number
}

TEST(CraterPlan, TooSmallTargetIsRefusedUnlessAllowed) {
  auto j = referenceQuartz();
  j["target"]["radius"] = 0.06;  // below 1.5 x 4.2 cm
  try {
    parseScene(j);
    FAIL() << "a 6 cm target for a 4.2 cm crater was accepted";
  } catch (const SceneError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("target.radius"), std::string::npos) << m;
    EXPECT_NE(m.find("allow_small_target"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  j["run"]["allow_small_target"] = true;
  EXPECT_NO_THROW(parseScene(j));
}

TEST(CraterPlan, ParticleCountIsWhatTheRunBuilds) {
  for (const char* geometry : {"3d", "rz"}) {
    auto j = testutil::smallImpactScene(0.04, 0.005, 0.001);
    j["geometry"] = geometry;
    j["run"]["settle_time"] = 0.0;  // the count, not the settled state
    const Scene s = parseScene(j);
    const auto plan = planScene(s);
    Simulation sim(s);
    sim.prepareTarget();
    sim.strike();
    EXPECT_EQ(plan["particles"]["total"].get<size_t>(), sim.particles().size()) << geometry;
    EXPECT_GT(plan["cost"]["steps_at_most"].get<long long>(), 0);
  }
}

// The count is arithmetic on the lattice (nothing is allocated): it must be the lattice the run
// builds, wall and projectile included, for every shape, geometry and mirror plane.
TEST(CraterPlan, ArithmeticCountEqualsTheBuiltLatticeForEveryShape) {
  const std::vector<std::pair<const char*, nlohmann::json>> patches = {
      {"3d full", nlohmann::json::object()},
      {"3d quarter", {{"symmetry", {{"x", true}, {"y", true}}}}},
      {"3d half y", {{"symmetry", {{"y", true}}}}},
      {"rz", {{"geometry", "rz"}}},
      {"cylinder", {{"target", {{"shape", "cylinder"}, {"radius", 0.04}, {"depth", 0.03}}}}},
      {"cylinder floor rz", {{"geometry", "rz"}, {"target", {{"shape", "cylinder"}, {"radius", 0.04}, {"walls", "floor"}}}}},
      {"box", {{"target", {{"shape", "box"}, {"radius", nullptr}, {"size_x", 0.05}, {"size_y", 0.07}, {"depth", 0.03}}}}},
      {"periodic box", {{"target", {{"shape", "box"}, {"radius", nullptr}, {"size_x", 0.05}, {"depth", 0.04}, {"periodic", true}}}}},
      {"sphere projectile", {{"projectile", {{"shape", "sphere"}, {"radius", 0.006}, {"height", nullptr}}}}},
      {"projectile narrower than h", {{"projectile", {{"radius", 0.003}}}, {"resolution", {{"h", 0.0055}}}}},
      {"fine shell", {{"target", {{"shell", 0.008}}}, {"resolution", {{"h", 0.0031}}}}}};
  for (const auto& [what, patch] : patches) {
    auto j = testutil::smallImpactScene(0.04, 0.005, 0.001);
    j.merge_patch(patch);
    j["run"]["settle_time"] = 0.0;
    const Scene s = parseScene(j);
    const ParticleCount c = countParticles(s);
    Particles P;
    buildTarget(s, s.targetMaterial(), P);
    size_t wall = 0;
    for (size_t i = 0; i < P.size(); ++i) wall += P.fixed[i];
    const size_t target = P.size();
    const size_t proj = buildProjectile(s, s.projectileMaterial(), P);
    EXPECT_TRUE(c.exact) << what;
    EXPECT_EQ(c.target, double(target)) << what;
    EXPECT_EQ(c.wall, double(wall)) << what;
    EXPECT_EQ(c.projectile, double(proj)) << what;
  }
}

TEST(CraterPlan, CliPlansATooSmallTargetAndSaysTheRunWouldRefuseIt) {
  const std::string scene = std::string(CRATERLAB_SOURCE_DIR) + "/scenes/reference_quartz_rz.json";
  const std::string cmd = std::string(CRATER_BIN) + " plan " + scene + " --set target.radius=0.05 --json";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  ASSERT_EQ(pclose(p), 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_FALSE(j["checks"][0]["ok"].get<bool>());
  EXPECT_TRUE(j["checks"][0]["crater_run_refuses"].get<bool>());
  EXPECT_EQ(j["geometry"].get<std::string>(), "rz");
}

TEST(CraterPlan, ListsTheCheaperModelsOfTheSameSceneWithTheirParticleCounts) {
  auto find = [](const nlohmann::json& alts, const std::string& model) -> const nlohmann::json* {
    for (const auto& a : alts)
      if (a["model"] == model) return &a;
    return nullptr;
  };
  // A vertical impact on a hemisphere, modelled in full 3d: rz and the quarter are offered, and
  // each count is what the plan of that model counts.
  auto j = testutil::smallImpactScene(0.04, 0.005, 0.001);
  const auto full = planScene(parseScene(j));
  EXPECT_EQ(full["model"], "3d full");
  ASSERT_EQ(full["alternatives"].size(), 2u);
  auto rz = j, quarter = j;
  rz["geometry"] = "rz";
  quarter["symmetry"] = {{"x", true}, {"y", true}};
  const auto* a_rz = find(full["alternatives"], "rz");
  const auto* a_q = find(full["alternatives"], "3d quarter");
  ASSERT_TRUE(a_rz && a_q);
  EXPECT_EQ((*a_rz)["particles"], planScene(parseScene(rz))["particles"]["total"]);
  EXPECT_EQ((*a_q)["particles"], planScene(parseScene(quarter))["particles"]["total"]);
  EXPECT_LT((*a_q)["wall_s_at_most"].get<double>(), 0.5 * full["cost"]["wall_s_at_most"].get<double>());
  EXPECT_NE((*a_rz)["agreement"].get<std::string>().find("r_p / h = 1"), std::string::npos);
  // From rz, the 3d models are offered and not rz itself.
  const auto from_rz = planScene(parseScene(rz));
  EXPECT_FALSE(find(from_rz["alternatives"], "rz"));
  EXPECT_TRUE(find(from_rz["alternatives"], "3d quarter"));
  EXPECT_EQ((*find(from_rz["alternatives"], "3d full"))["particles"], full["particles"]["total"]);
  // An oblique impact has one mirror plane, the plane of incidence y = 0: neither rz nor the
  // quarter is offered.
  auto oblique = j;
  oblique["projectile"]["angle_deg"] = 45;
  const auto obl = planScene(parseScene(oblique));
  ASSERT_EQ(obl["alternatives"].size(), 1u);
  EXPECT_EQ(obl["alternatives"][0]["model"], "3d half (symmetry.y)");
  EXPECT_EQ(obl["alternatives"][0]["particles"].get<size_t>() * 2, obl["particles"]["total"].get<size_t>());
  // Every offered set of --set options, applied to the scene file, selects the model it names.
  const auto file = std::filesystem::temp_directory_path() / ("crater_plan_alt_" + std::to_string(::getpid()) + ".json");
  for (const auto& [scene, plan] : {std::pair{j, full}, std::pair{rz, from_rz}, std::pair{oblique, obl}}) {
    std::ofstream(file) << scene.dump();
    for (const auto& a : plan["alternatives"]) {
      std::vector<std::string> sets;
      std::istringstream words(a["set"].get<std::string>());
      for (std::string w; words >> w;)
        if (w != "--set") sets.push_back(w);
      EXPECT_EQ(modelName(loadScene(file.string(), sets)), a["model"].get<std::string>()) << a["set"];
    }
  }
  std::filesystem::remove(file);
}

// With individual steps a graded target's coarse particles take longer steps (docs/model.md
// 1c): the plan counts each built particle with h_i / h = 2^(n + f) at 2^-n (1 - f / 2) of the
// fine steps, the power-of-two bins' rounding averaged over where the fine step falls in its
// bin; with global steps every particle at the fine step.
TEST(CraterPlan, GradedCostCountsCoarseParticlesAtTheirLongerSteps) {
  auto j = testutil::gradedRzScene();
  j["run"]["settle_time"] = 0.0;
  const Scene s = parseScene(j);
  ASSERT_TRUE(s.individual_steps);
  Particles P;
  buildTarget(s, s.targetMaterial(), P);
  buildProjectile(s, s.projectileMaterial(), P);
  // A wall particle steps at its pairs with the sand beside it (RateEvaluator::wallStepH):
  // the outermost moving ring's h.
  double outer = -1.0, beside_wall = 0.0;
  for (size_t i = 0; i < P.size(); ++i)
    if (P.body[i] == kTarget && !P.fixed[i] && P.x[i].norm() > outer) outer = P.x[i].norm(), beside_wall = P.h[i];
  double stepped = 0.0;
  for (size_t i = 0; i < P.size(); ++i) {
    const double h_step = P.fixed[i] ? 0.5 * (P.h[i] + beside_wall) : P.h[i];
    const double x = std::log2(h_step / s.h), n = std::floor(x);
    stepped += std::exp2(-n) * (1.0 - 0.5 * (x - n));
  }
  const auto plan = planScene(s);
  const auto& cost = plan["cost"];
  EXPECT_NEAR(cost["particles_per_fine_step"].get<double>(), stepped, 1e-9 * stepped);
  EXPECT_LT(stepped, 0.85 * double(P.size()));  // the coarse shells and the wall's longer steps save
  EXPECT_NEAR(cost["wall_s_at_most"].get<double>(),
              cost["end_time_s"].get<double>() / cost["time_step_s"].get<double>() * stepped *
                  cost["seconds_per_particle_step"].get<double>(),
              1e-3 * cost["wall_s_at_most"].get<double>());

  j["numerics"]["time_steps"] = "global";
  const auto global = planScene(parseScene(j));
  EXPECT_EQ(global["cost"]["particles_per_fine_step"].get<double>(), double(P.size()));
}

TEST(CraterPlan, ExpectedCostStopsWhereTheAutomaticEndShouldOnTheSameParticleSteps) {
  // The rule's settling (AutoEndRule: kSettleChecks checks end_time / 100 apart) is the plan's.
  EXPECT_DOUBLE_EQ(kPlanSettleFraction, AutoEndRule::kSettleChecks / 100.0);
  auto j = referenceQuartz();
  j["run"]["end_time"] = 0.3;
  j["run"]["auto_end"] = true;
  const Scene s = parseScene(j);
  const CraterPrediction p = predictCrater(s);
  ASSERT_TRUE(p.known);
  const auto plan = planScene(s);
  const auto& cost = plan["cost"];
  const auto& e = cost["expected"];
  // Formed after 0.8 sqrt(D / g) (Melosh 1989), D the predicted rim diameter; stopped 30 ms on.
  const double formed = 0.8 * std::sqrt(2.0 * p.radius / 9.8);
  EXPECT_NEAR(e["crater_formed_s"].get<double>(), formed, 1e-12);
  EXPECT_NEAR(e["end_s"].get<double>(), formed + 0.03, 1e-12);
  EXPECT_GT(e["end_s"].get<double>(), 0.09);  // the reference crater forms at 75-90 ms
  EXPECT_LT(e["end_s"].get<double>(), 0.13);
  // The same particle-steps per simulated second as the bound, to the expected end, at the
  // geometry's cost; 2 threads faster than one.
  const double rate = cost["particles_per_fine_step"].get<double>() / cost["time_step_s"].get<double>();
  EXPECT_NEAR(e["wall_s_one_core"].get<double>(),
              e["end_s"].get<double>() * rate * e["seconds_per_particle_step_one_core"].get<double>(),
              1e-9 * e["wall_s_one_core"].get<double>());
  EXPECT_LT(e["wall_s_two_threads"].get<double>(), e["wall_s_one_core"].get<double>());
  EXPECT_LT(e["wall_s_one_core"].get<double>(), cost["wall_s_at_most"].get<double>());
  EXPECT_NE(describePlan(plan).find("expected: the crater formed by ~"), std::string::npos);

  // Without the automatic end, or with no gravity to end the growth: to end_time.
  j["run"]["auto_end"] = false;
  EXPECT_DOUBLE_EQ(planScene(parseScene(j))["cost"]["expected"]["end_s"].get<double>(), 0.3);
  j["run"]["auto_end"] = true;
  j["gravity"] = 0.0;
  const auto weightless = planScene(parseScene(j))["cost"]["expected"];
  EXPECT_DOUBLE_EQ(weightless["end_s"].get<double>(), 0.3);
  EXPECT_EQ(weightless["crater_formed_s"].get<double>(), 0.0);
  // A short run ends at its end_time, before the crater has formed.
  j["gravity"] = 9.8;
  j["run"]["end_time"] = 0.02;
  EXPECT_DOUBLE_EQ(planScene(parseScene(j))["cost"]["expected"]["end_s"].get<double>(), 0.02);
}

TEST(CraterPlan, DurationsReadAsAPersonReadsThem) {
  EXPECT_EQ(describeDuration(45.2), "45 s");
  EXPECT_EQ(describeDuration(278.0), "4.6 min");
  EXPECT_EQ(describeDuration(5018.0), "83.6 min");
  EXPECT_EQ(describeDuration(19800.0), "5.5 h");
}
