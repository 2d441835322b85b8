#pragma once
// The sorting of a stretch of the pair list (pair_forces.hpp) into the pairs that touch, those in
// range apart, and those that just left the range: three compactions of the stretch's slots, a
// loop the compiler does not vectorise. Under AVX-512 (a -march build for such a CPU:
// WETGRAN_NATIVE) it runs 16 pairs at a time with masks and vector compresses; one slot at a time
// it took ~11 % of the dry pair loop (docs/performance.md). Both paths give the same lists; the
// tests compare them where the vector path is compiled.
#include <cstddef>
#include <cstdint>

#if defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512VL__)
#include <immintrin.h>
#define WETGRAN_STRETCH_SELECTION_AVX512 1
#endif

namespace wetgran {

/// Sizes of the three lists of select_stretch.
struct StretchSelection {
  std::size_t touching = 0, apart = 0, leaving = 0;
};

/// Spare entries the output arrays of select_stretch need beyond the stretch's m pairs: the
/// vector path stores whole vectors of 16.
inline constexpr std::size_t stretch_selection_spare = 16;

/// Of the m pairs (m <= 256) of a stretch whose first pair is k0, with squared distances
/// dist2[0, m) and pair flags flags[0, m): the slots s, in order, of those touching
/// (dist2 <= range2 and dist2 <= touch2) into `touching`, of those in range and apart into
/// `apart`, and the pair indices k0 + s of those out of range whose flags are set (they just left
/// the range) into `leaving`. A NaN distance is out of range. The outputs hold
/// m + stretch_selection_spare entries, and dist2 must be readable (initialised) up to m rounded
/// up to a multiple of 16.
inline StretchSelection select_stretch_one_by_one(const double* dist2, const std::uint8_t* flags, std::size_t m,
                                                  double range2, double touch2, std::uint32_t k0,
                                                  std::uint8_t* touching, std::uint8_t* apart,
                                                  std::uint32_t* leaving) {
  // Without branches: every slot is written at the next place of each list, and the counts
  // advance by the tests (the kinds are interleaved at random: a branch would be mispredicted).
  StretchSelection n;
  for (std::size_t s = 0; s < m; ++s) {
    const bool in_range = dist2[s] <= range2;
    const bool touches = in_range & (dist2[s] <= touch2);
    touching[n.touching] = static_cast<std::uint8_t>(s);
    apart[n.apart] = static_cast<std::uint8_t>(s);
    leaving[n.leaving] = k0 + static_cast<std::uint32_t>(s);
    n.touching += touches;
    n.apart += in_range & !touches;
    n.leaving += !in_range & (flags[s] != 0);
  }
  return n;
}

#ifdef WETGRAN_STRETCH_SELECTION_AVX512
/// select_stretch_one_by_one, 16 pairs at a time.
inline StretchSelection select_stretch_avx512(const double* dist2, const std::uint8_t* flags, std::size_t m,
                                              double range2, double touch2, std::uint32_t k0,
                                              std::uint8_t* touching, std::uint8_t* apart,
                                              std::uint32_t* leaving) {
  const __m512d range = _mm512_set1_pd(range2), touch = _mm512_set1_pd(touch2);
  const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  StretchSelection n;
  for (std::size_t s = 0; s < m; s += 16) {
    const std::size_t left = m - s;
    const auto valid = static_cast<__mmask16>(left >= 16 ? 0xFFFFu : (1u << left) - 1u);
    const auto valid_lo = static_cast<__mmask8>(valid), valid_hi = static_cast<__mmask8>(valid >> 8);
    // Whole loads of dist2, the lanes past m masked in the compares: a masked load cannot take
    // its data from the distance pass's stores still in flight, and waits for them (0.89x in
    // the dry step). The flags, past whose end nothing may be read, are loaded masked. The
    // compares are false for NaN.
    const __m512d d_lo = _mm512_loadu_pd(dist2 + s), d_hi = _mm512_loadu_pd(dist2 + s + 8);
    const auto in_lo = _mm512_mask_cmp_pd_mask(valid_lo, d_lo, range, _CMP_LE_OQ);
    const auto in_hi = _mm512_mask_cmp_pd_mask(valid_hi, d_hi, range, _CMP_LE_OQ);
    const auto touch_lo = _mm512_mask_cmp_pd_mask(in_lo, d_lo, touch, _CMP_LE_OQ);
    const auto touch_hi = _mm512_mask_cmp_pd_mask(in_hi, d_hi, touch, _CMP_LE_OQ);
    const auto in_range = static_cast<__mmask16>(in_lo | (static_cast<unsigned>(in_hi) << 8));
    const auto touches = static_cast<__mmask16>(touch_lo | (static_cast<unsigned>(touch_hi) << 8));
    const auto aparts = static_cast<__mmask16>(in_range & ~touches);
    const __m128i f = _mm_maskz_loadu_epi8(valid, flags + s);
    const auto left_range = static_cast<__mmask16>(valid & ~in_range & _mm_test_epi8_mask(f, f));
    const __m512i slot = _mm512_add_epi32(lane, _mm512_set1_epi32(static_cast<int>(s)));
    // Compresses into registers, then whole stores (a compress into memory is slow on Zen 4).
    _mm_storeu_si128(reinterpret_cast<__m128i*>(touching + n.touching),
                     _mm512_maskz_cvtepi32_epi8(0xFFFF, _mm512_maskz_compress_epi32(touches, slot)));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(apart + n.apart),
                     _mm512_maskz_cvtepi32_epi8(0xFFFF, _mm512_maskz_compress_epi32(aparts, slot)));
    _mm512_storeu_si512(leaving + n.leaving, _mm512_maskz_compress_epi32(
                                                 left_range, _mm512_add_epi32(slot, _mm512_set1_epi32(static_cast<int>(k0)))));
    n.touching += static_cast<std::size_t>(__builtin_popcount(touches));
    n.apart += static_cast<std::size_t>(__builtin_popcount(aparts));
    n.leaving += static_cast<std::size_t>(__builtin_popcount(left_range));
  }
  return n;
}
#endif

/// select_stretch_one_by_one, or its AVX-512 twin where it is compiled.
inline StretchSelection select_stretch(const double* dist2, const std::uint8_t* flags, std::size_t m, double range2,
                                       double touch2, std::uint32_t k0, std::uint8_t* touching, std::uint8_t* apart,
                                       std::uint32_t* leaving) {
#ifdef WETGRAN_STRETCH_SELECTION_AVX512
  return select_stretch_avx512(dist2, flags, m, range2, touch2, k0, touching, apart, leaving);
#else
  return select_stretch_one_by_one(dist2, flags, m, range2, touch2, k0, touching, apart, leaving);
#endif
}

}  // namespace wetgran
