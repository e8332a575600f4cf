// Behaviour: bad scene files give a one-line error naming the field, and a non-zero exit.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace {

struct Outcome {
  int status;
  std::string output;
};

Outcome runCrater(const std::string& scene_text, const std::string& extra = "") {
  const auto dir = std::filesystem::temp_directory_path() / ("crater_bad_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "scene.json";
  std::ofstream(file) << scene_text;
  const std::string cmd = std::string(CRATER_BIN) + " run " + file.string() + " --out " + (dir / "out").string() +
                          " --quiet " + extra + " 2>&1";
  Outcome o{0, ""};
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 512> buf{};
  while (fgets(buf.data(), buf.size(), p)) o.output += buf.data();
  const int st = pclose(p);
  o.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "result.json")) << "a result was written for a bad scene";
  std::filesystem::remove_all(dir);
  return o;
}

const char* kGood = R"({ "geometry": "3d",
  "target": { "shape": "hemisphere", "radius": 0.06, "shell": 0.005, "material": "quartz",
              "porosity": 0.4, "poisson": 0.25 },
  "projectile": { "shape": "cylinder", "radius": 0.005, "height": 0.01, "material": "polycarbonate",
                  "speed": 100.0, "angle_deg": 90 },
  "resolution": { "h": 0.005, "support": 2.0 }, "gravity": 9.8,
  "run": { "end_time": 0.3, "allow_small_target": true } })";

std::string replaced(const std::string& from, const std::string& to) {
  std::string s = kGood;
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

/// The same in geometry "rz" (the contact zone's cases).
std::string replacedRz(const std::string& from, const std::string& to) {
  std::string s = replaced(from, to);
  return s.replace(s.find("\"3d\""), 4, "\"rz\"");
}

struct BadCase {
  const char* name;
  std::string scene;
  const char* field;   // must appear in the message
  std::string extra = "";
};

}  // namespace

TEST(SceneErrors, EachKindGivesOneLineNamingTheFieldAndNonZeroExit) {
  const std::vector<BadCase> cases = {
      {"syntax error", replaced("\"gravity\": 9.8,", "\"gravity\": 9.8"), "syntax error"},
      {"porosity above 1", replaced("\"porosity\": 0.4", "\"porosity\": 1.2"), "target.porosity"},
      {"porosity exactly 1", replaced("\"porosity\": 0.4", "\"porosity\": 1.0"), "target.porosity"},
      {"negative speed", replaced("\"speed\": 100.0", "\"speed\": -5"), "projectile.speed"},
      {"unknown material", replaced("\"material\": \"quartz\"", "\"material\": \"cheese\""), "target.material"},
      {"unknown key", replaced("\"shell\": 0.005,", "\"shel\": 0.005,"), "target.shel"},
      {"wrong type", replaced("\"radius\": 0.06", "\"radius\": [1]"), "target.radius"},
      {"unknown shape", replaced("\"hemisphere\"", "\"donut\""), "target.shape"},
      {"unknown geometry", replaced("\"3d\"", "\"2d\""), "geometry"},
      {"oblique rz impact", [] { auto t = replaced("\"3d\"", "\"rz\""); return t.replace(t.find("\"angle_deg\": 90"), 15, "\"angle_deg\": 45"); }(),
       "projectile.angle_deg"},
      {"oblique impact mirrored across x = 0", [] { auto t = replaced("\"geometry\": \"3d\",", "\"geometry\": \"3d\", \"symmetry\": { \"x\": true },");
         return t.replace(t.find("\"angle_deg\": 90"), 15, "\"angle_deg\": 45"); }(), "symmetry.x"},
      {"box target in rz", [] { auto t = replaced("\"3d\"", "\"rz\"");
         return t.replace(t.find("\"shape\": \"hemisphere\", \"radius\": 0.06"), 37,
                          "\"shape\": \"box\", \"size_x\": 0.1, \"depth\": 0.05"); }(), "target.shape"},
      {"poisson out of range", replaced("\"poisson\": 0.25", "\"poisson\": 0.5"), "target.poisson"},
      {"zero h", replaced("\"h\": 0.005", "\"h\": 0"), "resolution.h"},
      {"unknown kernel correction", replaced("\"support\": 2.0 },", "\"support\": 2.0 }, \"numerics\": { \"kernel_correction\": \"sand\" },"),
       "numerics.kernel_correction"},
      {"support out of range", replaced("\"support\": 2.0", "\"support\": 9"), "resolution.support"},
      {"unknown viscosity scheme", replaced("\"support\": 2.0 },", "\"support\": 2.0 }, \"viscosity\": { \"scheme\": \"balsam\" },"), "viscosity.scheme"},
      {"alpha_min above alpha", replaced("\"support\": 2.0 },", "\"support\": 2.0 }, \"viscosity\": { \"scheme\": \"morris_monaghan\", \"alpha_min\": 2 },"), "viscosity.alpha_min"},
      {"graded radius inside the projectile's reach", replaced("\"support\": 2.0 }", "\"support\": 2.0, \"graded_radius\": 0.008 }"),
       "resolution.graded_radius"},
      {"h_far below h", replaced("\"support\": 2.0 }", "\"support\": 2.0, \"graded_radius\": 0.04, \"h_far\": 0.001 }"),
       "resolution.h_far"},
      {"grading ratio above 1.5", replaced("\"support\": 2.0 }", "\"support\": 2.0, \"graded_radius\": 0.04, \"grading_ratio\": 2 }"),
       "resolution.grading_ratio"},
      {"projectile coarser than the sand", replaced("\"support\": 2.0 }", "\"support\": 2.0, \"projectile_h\": 0.006 }"),
       "resolution.projectile_h"},
      {"projectile spacing neither a number nor fitted",
       replaced("\"support\": 2.0 }", "\"support\": 2.0, \"projectile_h\": \"fine\" }"), "resolution.projectile_h"},
      {"finer projectile in 3d", replaced("\"support\": 2.0 }", "\"support\": 2.0, \"projectile_h\": 0.003 }"),
       "resolution.projectile_h"},
      {"contact zone in 3d", replaced("\"support\": 2.0 }", "\"support\": 2.0, \"graded_radius\": 0.04, \"contact_h\": 0.0025 }"),
       "resolution.contact_h"},
      {"contact zone not finer than h", replaced("\"support\": 2.0 }", "\"support\": 2.0, \"graded_radius\": 0.04, \"contact_h\": 0.005 }"),
       "resolution.contact_h"},
      {"contact zone without a graded target",
       replacedRz("\"support\": 2.0 }", "\"support\": 2.0, \"contact_h\": 0.0025 }"),
       "resolution.contact_h"},
      {"contact radius inside the projectile",
       replacedRz("\"support\": 2.0 }", "\"support\": 2.0, \"graded_radius\": 0.04, \"contact_h\": 0.0025, \"contact_radius\": 0.003 }"),
       "resolution.contact_radius"},
      {"contact zone reaching beyond the graded radius",
       replacedRz("\"support\": 2.0 }", "\"support\": 2.0, \"graded_radius\": 0.04, \"contact_h\": 0.0025, \"contact_radius\": 0.035 }"),
       "resolution.contact_radius"},
      {"density floor at rho_0", replaced("\"support\": 2.0 },", "\"support\": 2.0 }, \"numerics\": { \"density_floor\": 1.0 },"),
       "numerics.density_floor"},
      {"negative density floor", replaced("\"support\": 2.0 },", "\"support\": 2.0 }, \"numerics\": { \"density_floor\": -0.1 },"),
       "numerics.density_floor"},
      {"target too small for the predicted crater", replaced(", \"allow_small_target\": true", ""), "target.radius"},
      {"auto radius without gravity", [] { auto t = replaced("\"radius\": 0.06", "\"radius\": \"auto\"");
         return t.replace(t.find("\"gravity\": 9.8"), 14, "\"gravity\": 0.0"); }(), "target.radius"},
      {"target too small for h", replaced("\"radius\": 0.06", "\"radius\": 0.01"), "resolution.h"},
      {"missing resolution", replaced("\"resolution\": { \"h\": 0.005, \"support\": 2.0 },", ""), "resolution"},
      {"elastic target", replaced("\"material\": \"quartz\"", "\"material\": \"polycarbonate\""), "target.material"},
      {"negative end time", replaced("\"end_time\": 0.3", "\"end_time\": -1"), "run.end_time"},
      {"bad override", kGood, "target.porosity", "--set target.porosity=-0.1"},
      {"projectile thinner than h", replaced("\"radius\": 0.005", "\"radius\": 0.001"), "projectile.radius"},
  };
  for (const auto& c : cases) {
    const Outcome o = runCrater(c.scene, c.extra);
    EXPECT_NE(o.status, 0) << c.name;
    EXPECT_NE(o.output.find(c.field), std::string::npos) << c.name << ": " << o.output;
    // One line: a single newline, at the end.
    EXPECT_EQ(std::count(o.output.begin(), o.output.end(), '\n'), 1) << c.name << ": " << o.output;
  }
}
