#include "wetgran/io/config.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <toml++/toml.h>

namespace wetgran {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// One key of the schema: how to read it into the parameters and write it back.
struct Key {
  std::string section, name, kind, range, doc;
  std::function<void(SimulationParameters&, const toml::node&, const std::string&)> read;
  std::function<std::string(const SimulationParameters&)> write;
};

std::string full(const Key& k) { return k.section + "." + k.name; }

[[noreturn]] void fail(const std::string& what) { throw ConfigError("config: " + what); }

std::string format_real(double v) {
  if (std::isinf(v)) return "\"inf\"";
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string quote(const std::string& s) {
  std::ostringstream out;
  out << toml::value<std::string>(s);
  return out.str();
}

double as_real(const toml::node& node, const std::string& key) {
  if (auto v = node.value_exact<double>()) return *v;
  if (auto v = node.value_exact<int64_t>()) return static_cast<double>(*v);
  std::ostringstream type;
  type << node.type();
  fail(fmt::format("{} must be a number, got a {}", key, type.str()));
}

/// A real key within [lo, hi] (open bounds where lo_open / hi_open).
Key real(std::string section, std::string name, std::function<double&(SimulationParameters&)> field,
         double lo, double hi, bool lo_open, std::string doc, bool allow_inf = false) {
  std::string range = fmt::format("{} {} {} {} {}", format_real(lo), lo_open ? "<" : "<=", name,
                                  "<=", std::isinf(hi) ? "inf" : format_real(hi));
  if (allow_inf) range += " or \"inf\"";
  Key k{section, name, "number", range, std::move(doc), {}, {}};
  k.read = [=](SimulationParameters& p, const toml::node& node, const std::string& key) {
    double v = 0.0;
    if (auto s = node.value_exact<std::string>()) {
      if (allow_inf && (*s == "inf" || *s == "Inf" || *s == "infinity")) v = inf;
      else fail(fmt::format("{} = \"{}\" is not a number; allowed: {}", key, *s, range));
    } else {
      v = as_real(node, key);
    }
    const bool ok = std::isinf(v) ? (allow_inf && v > 0) : (lo_open ? v > lo : v >= lo) && v <= hi;
    if (!ok || std::isnan(v)) fail(fmt::format("{} = {} is out of range; allowed: {}", key, v, range));
    field(p) = v;
  };
  k.write = [=](const SimulationParameters& p) {
    return format_real(field(const_cast<SimulationParameters&>(p)));
  };
  return k;
}

template <class Int>
Key integer(std::string section, std::string name, std::function<Int&(SimulationParameters&)> field,
            int64_t lo, int64_t hi, std::string doc) {
  std::string range = fmt::format("integer, {} <= {} <= {}", lo, name, hi);
  Key k{section, name, "integer", range, std::move(doc), {}, {}};
  k.read = [=](SimulationParameters& p, const toml::node& node, const std::string& key) {
    auto v = node.value_exact<int64_t>();
    if (!v) fail(fmt::format("{} must be an integer; allowed: {}", key, range));
    if (*v < lo || *v > hi) fail(fmt::format("{} = {} is out of range; allowed: {}", key, *v, range));
    field(p) = static_cast<Int>(*v);
  };
  k.write = [=](const SimulationParameters& p) {
    return fmt::format("{}", field(const_cast<SimulationParameters&>(p)));
  };
  return k;
}

Key boolean(std::string section, std::string name, std::function<bool&(SimulationParameters&)> field,
            std::string doc) {
  Key k{section, name, "boolean", "true or false", std::move(doc), {}, {}};
  k.read = [=](SimulationParameters& p, const toml::node& node, const std::string& key) {
    auto v = node.value_exact<bool>();
    if (!v) fail(fmt::format("{} must be true or false", key));
    field(p) = *v;
  };
  k.write = [=](const SimulationParameters& p) {
    return field(const_cast<SimulationParameters&>(p)) ? std::string("true") : std::string("false");
  };
  return k;
}

Key text(std::string section, std::string name, std::function<std::string&(SimulationParameters&)> field,
         std::string doc) {
  Key k{section, name, "string", "a string", std::move(doc), {}, {}};
  k.read = [=](SimulationParameters& p, const toml::node& node, const std::string& key) {
    auto v = node.value_exact<std::string>();
    if (!v) fail(fmt::format("{} must be a string", key));
    field(p) = *v;
  };
  k.write = [=](const SimulationParameters& p) { return quote(field(const_cast<SimulationParameters&>(p))); };
  return k;
}

const std::vector<Key>& schema() {
  using P = SimulationParameters;
  static const std::vector<Key> keys = [] {
    std::vector<Key> k;
    k.push_back(integer<int>("system", "N", [](P& p) -> int& { return p.system.N; }, 2, 10'000'000,
                             "number of grains"));
    k.push_back(integer<std::uint64_t>("system", "seed", [](P& p) -> std::uint64_t& { return p.system.seed; }, 0,
                                       std::numeric_limits<int64_t>::max(), "seed of the random initial gas"));
    k.push_back(real("system", "aspect", [](P& p) -> double& { return p.system.aspect; }, 0.25, 8.0, false,
                     "L2/L1 of the initial cell, L1 = L3 (2 doubles L2)"));
    k.push_back(real("material", "kappa", [](P& p) -> double& { return p.material.kappa; }, 10.0, 1e9, false,
                     "stiffness number (Etilde/P)^(2/3)"));
    k.push_back(real("material", "mu", [](P& p) -> double& { return p.material.mu; }, 0.0, 10.0, false,
                     "intergranular Coulomb friction coefficient"));
    k.push_back(real("material", "nu", [](P& p) -> double& { return p.material.nu; }, 0.0, 0.5, false,
                     "Poisson ratio (sets K_T/K_N = (2-2nu)/(2-nu))"));
    k.push_back(real("material", "zeta", [](P& p) -> double& { return p.material.zeta; }, 0.0, 2.0, false,
                     "normal damping as a fraction of critical"));
    k.push_back(real("capillary", "Pstar", [](P& p) -> double& { return p.capillary.Pstar; }, 0.0, 1e12, true,
                     "reduced pressure a^2 P / F0; \"inf\" for dry grains", true));
    k.push_back(real("capillary", "V", [](P& p) -> double& { return p.capillary.V; }, 1e-9, 0.1, false,
                     "meniscus volume, in a^3 (rupture distance D0 = V^(1/3))"));
    {
      Key law{"capillary", "law", "string", "\"maugis\" | \"soulie\" | \"willett\"",
              "capillary force law", {}, {}};
      law.read = [](P& p, const toml::node& node, const std::string& key) {
        auto v = node.value_exact<std::string>();
        static const std::map<std::string, CapillaryLawKind> laws = {
            {"maugis", CapillaryLawKind::maugis}, {"soulie", CapillaryLawKind::soulie},
            {"willett", CapillaryLawKind::willett}};
        if (!v || !laws.contains(*v))
          fail(fmt::format("{} = {} is not a known law; allowed: \"maugis\" | \"soulie\" | \"willett\"", key,
                           v ? "\"" + *v + "\"" : std::string("(not a string)")));
        p.capillary.law = laws.at(*v);
      };
      law.write = [](const P& p) {
        switch (p.capillary.law) {
          case CapillaryLawKind::soulie: return std::string("\"soulie\"");
          case CapillaryLawKind::willett: return std::string("\"willett\"");
          default: return std::string("\"maugis\"");
        }
      };
      k.push_back(law);
    }
    k.push_back(boolean("capillary", "hysteresis", [](P& p) -> bool& { return p.capillary.hysteresis; },
                        "bridges form at contact only (true) or whenever h <= D0 (false)"));
    k.push_back(real("shear", "I", [](P& p) -> double& { return p.shear.I; }, 0.0, 10.0, true,
                     "inertial number gammadot sqrt(m/(aP))"));
    k.push_back(real("shear", "strain", [](P& p) -> double& { return p.shear.strain; }, 0.0, 1e6, true,
                     "total shear strain to run"));
    {
      Key tr{"shear", "transient", "number", "0 <= transient < strain, or \"auto\"",
             "strain discarded before averaging, or \"auto\" (see docs/measurements.md)", {}, {}};
      tr.read = [](P& p, const toml::node& node, const std::string& key) {
        if (auto s = node.value_exact<std::string>()) {
          if (*s != "auto") fail(fmt::format("{} = \"{}\"; allowed: a number >= 0 or \"auto\"", key, *s));
          p.shear.transient_auto = true;
          return;
        }
        const double v = as_real(node, key);
        if (!(v >= 0.0)) fail(fmt::format("{} = {} is out of range; allowed: 0 <= transient < strain, or \"auto\"", key, v));
        p.shear.transient = v;
        p.shear.transient_auto = false;
      };
      tr.write = [](const P& p) { return p.shear.transient_auto ? std::string("\"auto\"") : format_real(p.shear.transient); };
      k.push_back(tr);
    }
    k.push_back(real("time_step", "safety", [](P& p) -> double& { return p.time_step.safety; }, 5.0, 1e5, false,
                     "dt = contact duration at force a^2 P (1 + 1/P*) / safety"));
    k.push_back(real("time_step", "dt", [](P& p) -> double& { return p.time_step.dt; }, 0.0, 1.0, false,
                     "explicit time step in t0 (0: computed from safety)"));
    k.push_back(boolean("barostat", "enabled", [](P& p) -> bool& { return p.barostat.enabled; },
                        "servo L2 on sigma_22 = P (false: fixed L2)"));
    k.push_back(real("barostat", "mass", [](P& p) -> double& { return p.barostat.mass; }, 0.0, 1e6, true,
                     "piston mass per grain at I = 0.1, in m (M_L = mass N (0.1/I)^2: a fixed inertial time in strain units)"));
    k.push_back(real("barostat", "damping", [](P& p) -> double& { return p.barostat.damping; }, 0.0, 1e6, true,
                     "piston damping: eta_L = damping L1 L3 P / (gammadot L2); the cell relaxes at the strain "
                     "rate (gammadot/damping) (sigma_22 - P)/P"));
    k.push_back(real("neighbor", "skin", [](P& p) -> double& { return p.neighbor.skin; }, 0.01, 1.0, false,
                     "Verlet skin, in a"));
    k.push_back(real("packing", "initial_phi", [](P& p) -> double& { return p.packing.initial_phi; }, 0.01, 0.35,
                     false, "solid fraction of the random gas before compression"));
    k.push_back(real("packing", "compression_rate", [](P& p) -> double& { return p.packing.compression_rate; }, 0.0,
                     1.0, true, "largest |d ln L/dt| of the isotropic compression, in 1/t0"));
    k.push_back(real("packing", "tolerance", [](P& p) -> double& { return p.packing.tolerance; }, 1e-6, 0.1, false,
                     "compression ends when |p/P - 1| is below this and the grains are at rest"));
    k.push_back(text("packing", "file", [](P& p) -> std::string& { return p.packing.file; },
                     "prepared packing to reuse (written there if absent); \"\": make one in the run"));
    k.push_back(real("output", "every", [](P& p) -> double& { return p.output.every; }, 0.0, 1e6, true,
                     "strain between time-series rows"));
    k.push_back(real("output", "checkpoint_every", [](P& p) -> double& { return p.output.checkpoint_every; }, 0.0,
                     1e6, true, "strain between checkpoints"));
    k.push_back(real("output", "snapshot_every", [](P& p) -> double& { return p.output.snapshot_every; }, 0.0, 1e6,
                     false, "strain between VTK snapshots (0: initial and final state only)"));
    k.push_back(real("output", "profile_every", [](P& p) -> double& { return p.output.profile_every; }, 0.0, 1e6,
                     false, "strain between instantaneous profiles in profiles_t.csv (0: none)"));
    const auto measure = [&](std::string name, bool MeasureParameters::*flag, std::string doc) {
      k.push_back(boolean("measure", std::move(name),
                          [flag](P& p) -> bool& { return p.measure.*flag; }, std::move(doc)));
    };
    measure("stress_parts", &MeasureParameters::stress_parts, "stress by pair class and by force type");
    measure("coordination", &MeasureParameters::coordination, "z(h) curve and rattlers");
    measure("profiles", &MeasureParameters::profiles, "velocity and solid-fraction profiles, Delta");
    measure("distributions", &MeasureParameters::distributions, "normal force pdfs");
    measure("lifetimes", &MeasureParameters::lifetimes, "contact and bridge lifetimes");
    measure("clusters", &MeasureParameters::clusters, "clusters of grains joined by old bridges");
    measure("fabric", &MeasureParameters::fabric, "fabric tensors of contacts and distant interactions");
    return k;
  }();
  return keys;
}

void apply_override(toml::table& table, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const auto dot = assignment.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    fail(fmt::format("--set {}: expected section.key=value", assignment));
  const std::string section = assignment.substr(0, dot);
  const std::string key = assignment.substr(dot + 1, eq - dot - 1);
  const std::string value = assignment.substr(eq + 1);
  if (!table.contains(section)) table.insert(section, toml::table{});
  toml::table* sec = table[section].as_table();
  if (!sec) fail(fmt::format("--set {}: [{}] is not a table", assignment, section));
  try {
    toml::table parsed = toml::parse("v = " + value);
    sec->insert_or_assign(key, *parsed.get("v"));
  } catch (const toml::parse_error&) {
    sec->insert_or_assign(key, value);  // a bare word: a string (e.g. law=soulie)
  }
}

}  // namespace

SimulationParameters parse_config(std::string_view text, const std::string& source,
                                  const std::vector<std::string>& overrides) {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream where;
    where << e.source().begin;
    fail(fmt::format("{}: {} (at {})", source, e.description(), where.str()));
  }
  for (const auto& o : overrides) apply_override(table, o);

  std::map<std::string, std::map<std::string, const Key*>> by_section;
  for (const Key& k : schema()) by_section[k.section][k.name] = &k;

  SimulationParameters params;
  for (const auto& [section_name, section_node] : table) {
    const std::string section(section_name.str());
    auto known = by_section.find(section);
    if (known == by_section.end()) {
      std::string all;
      for (const auto& [s, _] : by_section) all += (all.empty() ? "" : ", ") + ("[" + s + "]");
      fail(fmt::format("unknown section [{}]; known sections: {}", section, all));
    }
    const toml::table* sec = section_node.as_table();
    if (!sec) fail(fmt::format("{} must be a table [{}]", section, section));
    for (const auto& [key_name, node] : *sec) {
      const std::string key(key_name.str());
      auto spec = known->second.find(key);
      if (spec == known->second.end()) {
        std::string names;
        for (const auto& [n, _] : known->second) names += (names.empty() ? "" : ", ") + n;
        fail(fmt::format("unknown key {}.{}; known keys of [{}]: {}", section, key, section, names));
      }
      spec->second->read(params, node, section + "." + key);
    }
  }
  // Cross-key rules.
  if (!params.shear.transient_auto && params.shear.transient >= params.shear.strain)
    fail(fmt::format("shear.transient = {} must be below shear.strain = {}", params.shear.transient,
                     params.shear.strain));
  if (params.output.every > params.shear.strain)
    fail(fmt::format("output.every = {} exceeds shear.strain = {}", params.output.every, params.shear.strain));
  if (!params.capillary.dry() && params.capillary.rupture_distance() + 1.0 + params.neighbor.skin > 3.0)
    fail("capillary.V too large for the neighbour search: 1 + V^(1/3) + neighbor.skin must stay below 3 a");
  return params;
}

SimulationParameters load_config(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file);
  if (!in) fail(fmt::format("cannot read {}", file.string()));
  std::stringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), file.string(), overrides);
}

std::string resolved_config(const SimulationParameters& params) {
  std::string out = "# wetgran resolved config: every key, defaults written out (reduced units of MODEL.md)\n";
  std::string section;
  for (const Key& k : schema()) {
    if (k.section != section) {
      section = k.section;
      out += fmt::format("\n[{}]\n", section);
    }
    out += fmt::format("{} = {}  # {}; {}\n", k.name, k.write(params), k.doc, k.range);
  }
  return out;
}

std::string config_reference() {
  const SimulationParameters defaults;
  std::string out;
  for (const Key& k : schema())
    out += fmt::format("  {:<28} {} (default {})\n      {}\n", full(k), k.range, k.write(defaults), k.doc);
  return out;
}

}  // namespace wetgran
