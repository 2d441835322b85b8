// A run's state as a packing (wetgran packing --from): where the grains are, in the same cell,
// at rest, with the pressure of the interactions; and the same after a round trip through the
// packing file that packing.file reads.
#include <gtest/gtest.h>

#include <filesystem>

#include "wetgran/engine/packing_at_rest.hpp"
#include "wetgran/io/checkpoint.hpp"

using namespace wetgran;

namespace {

SimulationState sheared_state() {
  SimulationState s;
  s.grains.resize(3);
  s.grains.position = {{0.1, 0.2, 0.3}, {1.5, 0.5, 0.5}, {2.5, 1.5, 0.5}};
  s.grains.velocity = {{0.3, 0.0, 0.1}, {-0.2, 0.4, 0.0}, {0.0, 0.0, -0.5}};
  s.grains.spin = {{1.0, 0.0, 0.0}, {0.0, 2.0, 0.0}, {0.0, 0.0, 3.0}};
  s.grains.force[1] = {5.0, -1.0, 0.0};
  s.cell = LeesEdwardsCell(4.0, 5.0, 6.0);
  s.cell.set_shear_rate(0.1);
  s.cell.set_image_offset(1.25);
  s.virial[0][0] = 120.0;
  s.virial[1][1] = 90.0;
  s.virial[2][2] = 150.0;
  s.virial[0][1] = s.virial[1][0] = -40.0;  // shear stress: not part of the pressure
  s.steps = 12345;
  return s;
}

}  // namespace

TEST(PackingAtRest, KeepsPositionsAndCellAndStopsEveryGrain) {
  const SimulationState s = sheared_state();
  const Packing p = packing_at_rest(s);
  EXPECT_EQ(p.grains.position, s.grains.position);
  EXPECT_EQ(p.cell.L1(), s.cell.L1());
  EXPECT_EQ(p.cell.L2(), s.cell.L2());
  EXPECT_EQ(p.cell.L3(), s.cell.L3());
  EXPECT_EQ(p.cell.image_offset(), s.cell.image_offset());  // the images stay where the grains see them
  for (std::size_t a = 0; a < p.grains.size(); ++a) {
    EXPECT_EQ(p.grains.velocity[a], Vec3{});
    EXPECT_EQ(p.grains.spin[a], Vec3{});
    EXPECT_EQ(p.grains.force[a], Vec3{});
  }
  EXPECT_EQ(p.steps, s.steps);
}

TEST(PackingAtRest, PressureIsTheTraceOfTheVirialOverThreeVolumes) {
  const Packing p = packing_at_rest(sheared_state());
  EXPECT_DOUBLE_EQ(p.pressure, (120.0 + 90.0 + 150.0) / (3.0 * 4.0 * 5.0 * 6.0));
}

TEST(PackingAtRest, SurvivesThePackingFile) {
  const auto file = std::filesystem::temp_directory_path() / "wetgran_packing_at_rest.bin";
  const Packing p = packing_at_rest(sheared_state());
  save_packing(file, p);
  const Packing r = load_packing(file);
  std::filesystem::remove(file);
  EXPECT_EQ(r.grains.position, p.grains.position);
  EXPECT_EQ(r.cell.L2(), p.cell.L2());
  EXPECT_EQ(r.cell.image_offset(), p.cell.image_offset());
  EXPECT_EQ(r.pressure, p.pressure);
  for (const Vec3& v : r.grains.velocity) EXPECT_EQ(v, Vec3{});
}
