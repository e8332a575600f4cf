/// @file sound_speed_command.cpp
/// @brief `crater sound-speed`: V_p and V_s of a material's law at a pressure.
#include <cstdio>
#include <iostream>

#include "cli/commands.hpp"
#include "materials/material_library.hpp"
#include "util/config_reader.hpp"

namespace crater::cli {

void setupSoundSpeed(CLI::App& app, SoundSpeedOptions& o) {
  auto* c = app.add_subcommand("sound-speed", "V_p and V_s of the granular law at a pressure");
  c->add_option("--material", o.material, "material name")->required();
  c->add_option("--porosity", o.porosity, "porosity, [0, 1)");
  c->add_option("--poisson", o.poisson, "target Poisson ratio, (-1, 0.5)");
  c->add_option("--pressure", o.pressure, "pressure [Pa], >= 0")->required();
  c->add_flag("--json", o.json, "print JSON");
}

int runSoundSpeed(const SoundSpeedOptions& o) {
  nlohmann::json given = {{"porosity", o.porosity}, {"poisson", o.poisson}, {"pressure", o.pressure}};
  ObjectReader check(given, "");
  check.number("porosity", 0.0, 1.0, true);
  check.number("poisson", -1.0, 0.5, true, true);
  check.number("pressure", 0.0, 1e12);
  const Material m = MaterialLibrary::builtin().resolve(o.material, o.porosity, o.poisson, "--material");
  double vp, vs, rho;
  if (m.kind == MaterialKind::Granular) {
    vp = m.granular.vp(o.pressure);
    vs = m.granular.vs(o.pressure);
    rho = m.granular.density(o.pressure);
  } else {
    vp = m.elastic.vp();
    vs = m.elastic.vs();
    rho = m.elastic.density(o.pressure);
  }
  if (o.json) {
    std::cout << nlohmann::json{{"material", m.name}, {"porosity", o.porosity}, {"poisson", o.poisson},
                                {"pressure_pa", o.pressure}, {"density_kg_m3", rho}, {"vp_m_s", vp}, {"vs_m_s", vs}}
                     .dump()
              << "\n";
  } else {
    std::printf("%s at P = %g Pa (porosity %g, Poisson %g): rho = %.6g kg/m^3, V_p = %.6g m/s, V_s = %.6g m/s\n",
                m.name.c_str(), o.pressure, o.porosity, o.poisson, rho, vp, vs);
  }
  return 0;
}

}  // namespace crater::cli
