// The sorting of a stretch's pairs into contacts, pairs in range apart and pairs that just left
// the range (interact/stretch_selection.hpp): the same lists as a plain loop that appends them,
// for every stretch length (whole vectors of 16, tails, one pair), pairs exactly at the range and
// at the touch, NaN distances and every flag value; and the vector path (compiled under AVX-512 only) the same as the
// one-by-one path. Neither may write past the spare entries it is given.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

#include "wetgran/interact/stretch_selection.hpp"

using namespace wetgran;

namespace {

constexpr std::size_t max_stretch = 64;
constexpr std::uint8_t untouched = 0xAB;
constexpr std::uint32_t untouched_pair = 0xDEADBEEF;

struct Stretch {
  std::vector<double> dist2 = std::vector<double>(max_stretch, 0.0);
  std::vector<std::uint8_t> flags;
};

/// m pairs around the range and the touch: some exactly at either, some NaN; random flags.
Stretch random_stretch(std::size_t m, double range2, double touch2, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.5 * range2);
  std::uniform_int_distribution<int> pick(0, 9), flag(0, 3);
  Stretch st;
  for (std::size_t s = 0; s < m; ++s) {
    const int kind = pick(rng);
    st.dist2[s] = kind == 0   ? range2
                  : kind == 1 ? std::numeric_limits<double>::quiet_NaN()
                  : kind == 2 ? touch2
                              : u(rng);
    st.flags.push_back(static_cast<std::uint8_t>(flag(rng)));
  }
  return st;
}

struct Lists {
  std::vector<std::uint8_t> touching, apart;
  std::vector<std::uint32_t> leaving;
  bool operator==(const Lists&) const = default;
};

Lists appended(const Stretch& st, std::size_t m, double range2, double touch2, std::uint32_t k0) {
  Lists l;
  for (std::size_t s = 0; s < m; ++s) {
    if (st.dist2[s] <= range2 && st.dist2[s] <= touch2)
      l.touching.push_back(static_cast<std::uint8_t>(s));
    else if (st.dist2[s] <= range2)
      l.apart.push_back(static_cast<std::uint8_t>(s));
    else if (st.flags[s] != 0)
      l.leaving.push_back(k0 + static_cast<std::uint32_t>(s));
  }
  return l;
}

template <class Select>
Lists selected(Select select, const Stretch& st, std::size_t m, double range2, double touch2, std::uint32_t k0) {
  // The outputs hold m + spare entries, then guards that must stay as they are.
  const std::size_t room = m + stretch_selection_spare;
  std::vector<std::uint8_t> touching(room + 8, untouched), apart(room + 8, untouched);
  std::vector<std::uint32_t> leaving(room + 8, untouched_pair);
  const StretchSelection n = select(st.dist2.data(), st.flags.data(), m, range2, touch2, k0, touching.data(),
                                    apart.data(), leaving.data());
  for (std::size_t g = room; g < room + 8; ++g) {
    EXPECT_EQ(touching[g], untouched) << "wrote past the spare entries";
    EXPECT_EQ(apart[g], untouched) << "wrote past the spare entries";
    EXPECT_EQ(leaving[g], untouched_pair) << "wrote past the spare entries";
  }
  EXPECT_LE(n.touching + n.apart + n.leaving, m);
  const auto first = [](const auto& v, std::size_t count) {
    return std::remove_cvref_t<decltype(v)>(v.begin(), v.begin() + static_cast<long>(count));
  };
  return {first(touching, n.touching), first(apart, n.apart), first(leaving, n.leaving)};
}

}  // namespace

TEST(StretchSelection, SortsTheStretchInOrderAsAPlainLoopDoes) {
  std::mt19937 rng(5);
  // Wet: the touch inside the range. Dry: the range at the touch (range2 = a^2, touch2 its root's
  // largest square, one ulp above: the pair must pass both tests to touch).
  for (const auto& [range2, touch2] : {std::pair{1.21, 1.0}, std::pair{1.0, std::nextafter(1.0, 2.0)}}) {
    std::size_t counts[3] = {};
    for (const std::size_t m : {1, 2, 7, 8, 9, 15, 16, 17, 31, 33, 48, 63, 64}) {
      for (int trial = 0; trial < 20; ++trial) {
        const Stretch st = random_stretch(m, range2, touch2, rng);
        const std::uint32_t k0 = 1000000u + static_cast<std::uint32_t>(trial) * 64u;
        const Lists expected = appended(st, m, range2, touch2, k0);
        EXPECT_TRUE(selected(select_stretch, st, m, range2, touch2, k0) == expected) << "m = " << m;
        EXPECT_TRUE(selected(select_stretch_one_by_one, st, m, range2, touch2, k0) == expected) << "m = " << m;
        counts[0] += expected.touching.size();
        counts[1] += expected.apart.size();
        counts[2] += expected.leaving.size();
      }
    }
    EXPECT_GT(counts[0], 200u) << "the cases hold contacts in numbers";
    EXPECT_GT(counts[2], 200u) << "the cases hold pairs that left the range in numbers";
    if (touch2 < range2)
      EXPECT_GT(counts[1], 200u) << "the cases hold pairs apart in numbers";
    else
      EXPECT_EQ(counts[1], 0u) << "dry: every pair in range touches";
  }
}

TEST(StretchSelection, AtTheRangeOrTheTouchIsInsideAndNanIsOut) {
  Stretch st;
  st.dist2[0] = 1.0;                       // at the touch: a contact
  st.dist2[1] = 1.21;                      // at the range: apart
  st.dist2[2] = std::nextafter(1.21, 2.0);  // just out
  st.dist2[3] = std::numeric_limits<double>::quiet_NaN();
  st.flags = {0, 0, 1, 2};
  const Lists got = selected(select_stretch, st, 4, 1.21, 1.0, 7);
  EXPECT_EQ(got.touching, (std::vector<std::uint8_t>{0}));
  EXPECT_EQ(got.apart, (std::vector<std::uint8_t>{1}));
  EXPECT_EQ(got.leaving, (std::vector<std::uint32_t>{9, 10}));
}

#ifdef WETGRAN_STRETCH_SELECTION_AVX512
TEST(StretchSelection, VectorPathIsTheOneByOnePath) {
  std::mt19937 rng(9);
  for (std::size_t m = 1; m <= max_stretch; ++m) {
    const Stretch st = random_stretch(m, 1.21, 1.0, rng);
    EXPECT_TRUE(selected(select_stretch_avx512, st, m, 1.21, 1.0, 64) ==
                selected(select_stretch_one_by_one, st, m, 1.21, 1.0, 64))
        << "m = " << m;
  }
}
#endif
