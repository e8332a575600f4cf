#include "materials/material_library.hpp"

#include <set>

#include "util/config_reader.hpp"

namespace crater {

extern const char* const kMaterialLibraryJson;

MaterialLibrary MaterialLibrary::builtin() {
  MaterialLibrary lib;
  lib.entries_ = nlohmann::json::parse(kMaterialLibraryJson);
  return lib;
}

void MaterialLibrary::merge(const nlohmann::json& overrides, const std::string& path) {
  if (!overrides.is_object()) throw SceneError(path + ": expected an object of materials");
  for (auto it = overrides.begin(); it != overrides.end(); ++it) {
    const std::string p = path + "." + it.key();
    if (!it.value().is_object()) throw SceneError(p + ": expected an object");
    auto& e = entries_[it.key()];
    if (e.is_null() || e.contains("alias")) e = nlohmann::json::object();
    for (auto f = it.value().begin(); f != it.value().end(); ++f) e[f.key()] = f.value();
  }
  // Validate once all are in, so that the error names the override (and aliases between the
  // scene's own entries resolve).
  for (auto it = overrides.begin(); it != overrides.end(); ++it) resolve(it.key(), path + "." + it.key());
}

bool MaterialLibrary::contains(const std::string& name) const { return entries_.contains(name); }

std::vector<std::string> MaterialLibrary::names() const {
  std::vector<std::string> n;
  for (auto it = entries_.begin(); it != entries_.end(); ++it) n.push_back(it.key());
  return n;
}

std::string MaterialLibrary::canonical(const std::string& name, const std::string& path) const {
  auto known = [&] {
    std::string list;
    for (const auto& k : names()) list += (list.empty() ? "" : ", ") + k;
    return list;
  };
  if (!entries_.contains(name))
    throw SceneError(path + " = \"" + name + "\" is not a known material (known: " + known() + ")");
  std::string n = name, chain = name;
  std::set<std::string> seen{name};
  while (true) {
    const auto& e = entries_.at(n);
    if (!e.contains("alias")) return n;
    if (!e["alias"].is_string()) throw SceneError("materials." + n + ".alias: expected a material name");
    const std::string next = e["alias"].get<std::string>();
    chain += " -> " + next;
    if (!seen.insert(next).second) throw SceneError(path + " = \"" + name + "\": the aliases loop (" + chain + ")");
    if (!entries_.contains(next))
      throw SceneError(path + " = \"" + name + "\": materials." + n + " is an alias of \"" + next +
                       "\", which is not a known material (known: " + known() + ")");
    n = next;
  }
}

Material MaterialLibrary::resolve(const std::string& name, double porosity, double poisson,
                                  const std::string& path) const {
  const std::string cname = canonical(name, path);
  ObjectReader r(entries_.at(cname), "materials." + cname);
  Material m;
  m.name = cname;
  r.string("description", "");
  const std::string kind = r.choice("kind", "granular", {"granular", "elastic"});
  const double inf = std::numeric_limits<double>::infinity();
  if (kind == "granular") {
    m.kind = MaterialKind::Granular;
    m.granular.rho_s = r.number("grain_density", 0.0, inf, false, true);
    m.granular.G_s = r.number("grain_shear_modulus", 0.0, inf, false, true);
    m.granular.nu_s = r.number("grain_poisson", -1.0, 0.5, true, true);
    m.grain_bulk_modulus = r.number("grain_bulk_modulus", 0.0, 0.0, inf);
    m.granular.n = r.number("contacts", 9.0, 1.0, 20.0);
    double f = -1.0;
    if (r.has("repose_angle_deg"))
      f = DruckerPrager::frictionFromRepose(r.number("repose_angle_deg", 0.0, 90.0, true, true) * M_PI / 180.0);
    if (r.has("friction")) f = r.number("friction", 0.0, 10.0);
    if (f < 0.0) throw SceneError(r.at("friction") + ": missing (give friction or repose_angle_deg)");
    m.dp.f = f;
    m.dp.Y0 = r.number("cohesion", 0.0, 0.0, inf);
    m.dp.Ymax = r.number("yield_cap", 1e10, 0.0, inf, false, true);
    if (r.has("crater_scaling")) {
      auto c = r.object("crater_scaling");
      m.crater_scaling.known = true;
      m.crater_scaling.a = c.number("a", -0.99, 0.0, true);
      m.crater_scaling.C0 = c.number("C0", 0.0, 100.0, false, true);
      m.crater_scaling.source = c.string("source", "");
      c.finish();
    }
    m.granular.phi0 = porosity;
    m.granular.nu_t = poisson;
  } else {
    m.kind = MaterialKind::Elastic;
    m.elastic.rho_ref = r.number("density", 0.0, inf, false, true);
    m.elastic.G = r.number("shear_modulus", 0.0, inf, false, true);
    m.elastic.K = r.number("bulk_modulus", 0.0, inf, false, true);
    r.number("poisson", 0.3, -1.0, 0.5, true, true);
    m.vm.Y = r.number("yield_strength", 1e30, 0.0, inf, false, true);
  }
  r.finish();
  return m;
}

}  // namespace crater
