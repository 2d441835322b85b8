#pragma once
// Loops over the grains on several threads, each thread on one contiguous block of grains:
// [n t / T, n (t + 1) / T). The stress sums and the passes outside a step use these blocks; the
// step's own passes use the pair loop's blocks (cut where its pairs split evenly,
// interact/threaded_pair_loop.hpp), so that each grain's data stays in the cache of one core (on
// these machines a cache line moved between the two cores costs more than the arithmetic done on
// it).
#include <omp.h>

#include <cstddef>
#include <vector>

namespace wetgran {

/// First grain of block t of T, for n grains.
constexpr std::size_t block_begin(std::size_t n, std::size_t t, std::size_t T) { return n * t / T; }

/// body(a0, a1) once for each block of grains [a0, a1), each on its thread (on 1 thread:
/// body(0, n)).
template <class Body>
void for_each_block(std::size_t n, int threads, Body&& body) {
  if (threads <= 1) return body(std::size_t{0}, n);
#pragma omp parallel num_threads(threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num()), T = static_cast<std::size_t>(omp_get_num_threads());
    body(block_begin(n, t, T), block_begin(n, t + 1, T));
  }
}

/// Sum of block_sum(a0, a1) over the blocks, added in block order: the result depends on the
/// thread count only by round-off and is the same from run to run.
template <class BlockSum>
double sum_over_blocks(std::size_t n, int threads, BlockSum&& block_sum) {
  if (threads <= 1) return block_sum(std::size_t{0}, n);
  // One buffer per calling thread, reused: no allocation in the step. The region's threads must
  // all see the caller's buffer (a thread_local named inside the region would be their own).
  static thread_local std::vector<double> buffer;
  std::vector<double>& part = buffer;
  part.assign(static_cast<std::size_t>(threads), 0.0);
#pragma omp parallel num_threads(threads)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num()), T = static_cast<std::size_t>(omp_get_num_threads());
    part[t] = block_sum(block_begin(n, t, T), block_begin(n, t + 1, T));
  }
  double sum = 0.0;
  for (double p : part) sum += p;
  return sum;
}

/// Sum of term(a) over the grains, by sum_over_blocks.
template <class Term>
double sum_over_grains(std::size_t n, int threads, Term&& term) {
  return sum_over_blocks(n, threads, [&](std::size_t a0, std::size_t a1) {
    double sum = 0.0;
    for (std::size_t a = a0; a < a1; ++a) sum += term(a);
    return sum;
  });
}

}  // namespace wetgran
