#include "wetgran/io/checkpoint.hpp"

#include <stdexcept>

#include "wetgran/io/binary_file.hpp"

namespace wetgran {
namespace {

void put_cell(BinaryWriter& w, const LeesEdwardsCell& c) {
  w.put(c.L1());
  w.put(c.L2());
  w.put(c.L3());
  w.put(c.shear_rate());
  w.put(c.image_offset());
}

LeesEdwardsCell get_cell(BinaryReader& r) {
  const double L1 = r.get<double>(), L2 = r.get<double>(), L3 = r.get<double>();
  LeesEdwardsCell c(L1, L2, L3);
  c.set_shear_rate(r.get<double>());
  c.set_image_offset(r.get<double>());
  return c;
}

void put_grains(BinaryWriter& w, const Particles& g) {
  w.put_vector(g.position);
  w.put_vector(g.velocity);
  w.put_vector(g.spin);
  w.put_vector(g.force);
  w.put_vector(g.torque);
  w.put_vector(g.id);
}

Particles get_grains(BinaryReader& r) {
  Particles g;
  g.position = r.get_vector<Vec3>();
  g.velocity = r.get_vector<Vec3>();
  g.spin = r.get_vector<Vec3>();
  g.force = r.get_vector<Vec3>();
  g.torque = r.get_vector<Vec3>();
  g.id = r.get_vector<std::uint32_t>();
  const std::size_t n = g.position.size();
  if (g.velocity.size() != n || g.spin.size() != n || g.force.size() != n || g.torque.size() != n ||
      g.id.size() != n)
    throw BinaryFileError("corrupt file (grain arrays of different lengths)");
  return g;
}

}  // namespace

void save_checkpoint(const std::filesystem::path& file, const Checkpoint& c) {
  // A checkpoint does not say which step its force parts are from: it is written only when
  // they are the last step's, and a resumed Simulation takes them as such.
  if (!c.state.force_parts_current)
    throw std::logic_error("checkpoint of a state whose pair force parts are older than its last step");
  BinaryWriter w;
  w.put_string(c.config);
  w.put(c.dynamics_revision);
  const SimulationState& s = c.state;
  put_grains(w, s.grains);
  put_cell(w, s.cell);
  const PairStore& p = s.pairs;
  w.put_vector(p.i);
  w.put_vector(p.j);
  w.put_vector(p.tangential_force);
  w.put_vector(p.previous_deflection);
  w.put_vector(p.flags);
  w.put_vector(p.contact_birth);
  w.put_vector(p.bridge_birth);
  w.put_vector(p.normal_elastic);
  w.put_vector(p.normal_viscous);
  w.put_vector(p.capillary);
  w.put_vector(s.tracking.displacement);
  w.put(s.tracking.build_time);
  w.put(s.tracking.build_L2);
  w.put(s.tracking.builds);
  w.put(s.servo_rate);
  w.put(s.servo_damping);
  w.put(s.steps);
  w.put(s.virial);
  w.put(c.progress);
  w.put<std::uint64_t>(c.columns.size());
  for (const auto& name : c.columns) w.put_string(name);
  w.put_vector(c.rows);
  w.put_vector(c.observers);
  w.save(file, checkpoint_magic, checkpoint_version);
}

Checkpoint load_checkpoint(const std::filesystem::path& file) {
  BinaryReader r(file, checkpoint_magic, 1, checkpoint_version);
  Checkpoint c;
  c.config = r.get_string();
  c.dynamics_revision = r.version() >= 2 ? r.get<std::uint32_t>() : 1;
  SimulationState& s = c.state;
  s.grains = get_grains(r);
  s.cell = get_cell(r);
  PairStore& p = s.pairs;
  p.i = r.get_vector<std::uint32_t>();
  p.j = r.get_vector<std::uint32_t>();
  p.tangential_force = r.get_vector<Vec3>();
  p.previous_deflection = r.get_vector<double>();
  p.flags = r.get_vector<std::uint8_t>();
  p.contact_birth = r.get_vector<double>();
  p.bridge_birth = r.get_vector<double>();
  p.normal_elastic = r.get_vector<double>();
  p.normal_viscous = r.get_vector<double>();
  p.capillary = r.get_vector<double>();
  s.tracking.displacement = r.get_vector<Vec3>();
  s.tracking.build_time = r.get<double>();
  s.tracking.build_L2 = r.get<double>();
  s.tracking.builds = r.get<long>();
  s.servo_rate = r.get<double>();
  s.servo_damping = r.get<double>();
  s.steps = r.get<long>();
  const auto virial = r.get<std::array<std::array<double, 3>, 3>>();
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) s.virial[a][b] = virial[a][b];
  c.progress = r.get<RunProgress>();
  const auto ncol = r.get<std::uint64_t>();
  if (ncol > 10000) throw BinaryFileError(file.string() + ": corrupt file (column count)");
  for (std::uint64_t k = 0; k < ncol; ++k) c.columns.push_back(r.get_string());
  c.rows = r.get_vector<double>();
  c.observers = r.get_vector<char>();
  r.expect_end();
  const std::size_t np = p.i.size();
  if (p.j.size() != np || p.tangential_force.size() != np || p.flags.size() != np ||
      p.capillary.size() != np || s.tracking.displacement.size() != s.grains.size())
    throw BinaryFileError(file.string() + ": corrupt file (pair arrays of different lengths)");
  return c;
}

void save_packing(const std::filesystem::path& file, const Packing& packing) {
  BinaryWriter w;
  put_cell(w, packing.cell);
  w.put_vector(packing.grains.position);
  w.put(packing.pressure);
  w.put(packing.steps);
  w.save(file, packing_magic, packing_version);
}

Packing load_packing(const std::filesystem::path& file) {
  BinaryReader r(file, packing_magic, packing_version);
  Packing packing;
  packing.cell = get_cell(r);
  const auto positions = r.get_vector<Vec3>();
  packing.grains.resize(positions.size());
  packing.grains.position = positions;
  packing.pressure = r.get<double>();
  packing.steps = r.get<long>();
  r.expect_end();
  return packing;
}

}  // namespace wetgran
