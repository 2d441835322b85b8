#pragma once
// The one pair loop that runs every interaction law (HOOMD-style: one generic loop, small
// evaluators). The capillary law is a template parameter resolved once per step by std::visit,
// never per pair.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <type_traits>
#include <vector>

#include "wetgran/cell/lees_edwards_cell.hpp"
#include "wetgran/interact/capillary_laws.hpp"
#include "wetgran/interact/contact_batch.hpp"
#include "wetgran/interact/hertz_mindlin.hpp"
#include "wetgran/interact/stretch_selection.hpp"
#include "wetgran/state/interaction_events.hpp"
#include "wetgran/state/pair_store.hpp"
#include "wetgran/state/particles.hpp"

namespace wetgran {

/// The largest x with sqrt(x) <= a: `dist2 <= it` is exactly `sqrt(dist2) - a <= 0` (sqrt is
/// correctly rounded and monotonic), a touch test that needs no root.
inline double largest_square_with_root_at_most(double a) {
  double t = a * a;
  while (std::sqrt(t) > a) t = std::nextafter(t, 0.0);
  while (std::sqrt(std::nextafter(t, 2.0 * t + 1.0)) <= a) t = std::nextafter(t, 2.0 * t + 1.0);
  return t;
}

/// Dry grains (P* = inf): no bridges at all.
struct NoCapillarity {
  [[nodiscard]] double force(double) const { return 0.0; }
};

/// What the step needs from the pair loop besides forces: the virial (for the servo) and
/// blow-up diagnostics.
struct PairLoopResult {
  double virial[3][3] = {};     ///< sum over pairs of F_ij,a r_ij,b, in a^3 P
  double largest_deflection = 0.0;  ///< max delta over contacts, in a
  std::size_t deepest_pair = 0;     ///< index of that contact in the pair store
};

/// A share of a pair's force and torque on a grain that another thread owns, kept for the owner
/// (ThreadedPairLoop): it subtracts `force` and adds `torque` (so -f for an i, f for a j:
/// x - (-f) is x + f, bit for bit); a distant bridge's share has no torque.
struct DeferredForce {
  std::uint32_t grain;
  bool with_torque;
  Vec3 force, torque;
};

/// Grains that another thread owns: from `first` on. Their shares of the forces are not added
/// but appended to `deferred`, in the loop's order, for their owner to add after the loop.
struct ForeignGrains {
  std::uint32_t first = 0;
  std::vector<DeferredForce>* deferred = nullptr;
};

/// Pairs per block of the pair loop's walk over a list of n_pairs (pair_forces_range): 8
/// stretches, doubled while a block stays under 1/32 of the list (the threads' cuts fall on
/// blocks: finer than 4 % of the list). A function of the list's length only: the same on
/// every thread count.
constexpr std::size_t pair_walk_block(std::size_t n_pairs) {
  std::size_t block = 8 * ContactBatch::capacity;
  while (2 * block <= n_pairs / 32) block *= 2;
  return block;
}

struct PairLoopInput {
  HertzMindlin contact;
  BridgeRule bridge_rule{0.0, true};
  double dt = 0.0;              ///< time step, t0
  double time = 0.0;            ///< time at which forces are evaluated, t0
  double dilation_rate = 0.0;   ///< L2dot / L2, the servo's affine strain rate along 2, 1/t0
  /// Write the contacts' F_N^e, F_N^v and F_cap and the distant bridges' F_cap into the pair
  /// store. Only observers and snapshots read them, at their sampling steps; the dynamics never
  /// do. Skipping them on the other steps saves three or four streams of stores through the pair
  /// arrays.
  bool record_force_parts = true;
};

/// The pair loop over pairs [begin, end): forces and torques are added to `force` and `torque`
/// (arrays indexed by grain), per-pair results and history are written to `pairs`, contact and
/// bridge ends appended to `ended` (if not null), the virial and diagnostics added to `result`.
/// Pairs beyond the interaction range cost a distance and nothing else. With `deferring`, the
/// shares of grains >= foreign.first are deferred instead of added (ForeignGrains; a template
/// parameter: the 1-thread loop keeps no test for it).
///
/// The list is walked in blocks of pair_walk_block(pairs.size()) pairs, at multiples of it from
/// the list's start (begin must be one), from the last block to the first, each block in
/// stretches of ContactBatch::capacity pairs in order (PairSplit: every split at whole blocks
/// then sums each grain's force in the same order). The virial is summed stretch by stretch,
/// each stretch's from zero: the stretches' sums are appended to stretch_virials in the walk's
/// order if it is not null (the caller adds them up), else added into `result` as it goes.
///
/// In each stretch, a scalar pass finds the pairs in range, keeps the books of contacts and
/// bridges that form or end, applies the distant bridges' forces and gathers the contacts into a
/// ContactBatch; the contact law then runs on the whole batch (vectorised, contact_batch.hpp),
/// and a last pass scatters its forces and history.
template <class Law, bool deferring = false>
void pair_forces_range(const PairLoopInput& in, const Law& law, const LeesEdwardsCell& cell,
                       const Particles& grains, PairStore& pairs, std::size_t begin, std::size_t end,
                       Vec3* force, Vec3* torque, std::vector<InteractionEnd>* ended,
                       PairLoopResult& result, ForeignGrains foreign = {},
                       std::vector<BatchVirial>* stretch_virials = nullptr) {
  constexpr bool wet = !std::is_same_v<Law, NoCapillarity>;
  // Local copies: stores through the force arrays (double) could otherwise alias the cell's and
  // the laws' double members, and force a reload of every parameter at every pair.
  const LeesEdwardsCell box = cell;
  const HertzMindlin contact = in.contact;
  const Law capillary_law = law;
  const BridgeRule bridge_rule = in.bridge_rule;
  const double time = in.time, dt = in.dt, dilation_rate = in.dilation_rate;
  const bool record_force_parts = in.record_force_parts;
  const double image_velocity = box.image_velocity();
  const double a = Particles::diameter;
  const double range = a + (wet ? bridge_rule.rupture_distance : 0.0);
  const double range2 = range * range;
  const double touch2 = largest_square_with_root_at_most(a);
  // Every law is its contact value at every overlap (capillary_laws.hpp): one evaluation per
  // call serves all its contacts.
  const double contact_capillary = wet ? capillary_law.force(0.0) : 0.0;

  const Vec3* position = grains.position.data();
  const Vec3* velocity = grains.velocity.data();
  const Vec3* spin = grains.spin.data();
  const std::uint32_t* id = grains.id.data();
  const std::uint32_t* pi = pairs.i.data();
  const std::uint32_t* pj = pairs.j.data();
  std::uint8_t* pflags = pairs.flags.data();
  Vec3* tangential = pairs.tangential_force.data();
  double* previous = pairs.previous_deflection.data();
  double* contact_birth = pairs.contact_birth.data();
  double* bridge_birth = pairs.bridge_birth.data();
  double* normal_elastic = pairs.normal_elastic.data();
  double* normal_viscous = pairs.normal_viscous.data();
  double* capillary = pairs.capillary.data();
  double largest_deflection = result.largest_deflection;
  std::size_t deepest_pair = result.deepest_pair;
  BatchVirial virial, virial_so_far;
  ContactBatch batch;
  // Deferring: a share on a grain of a later block is left to its owner (an i is one only where
  // the next thread's cut falls inside that grain's pairs: PairSplit).
  const auto add_share = [&foreign, force, torque](std::uint32_t x, const Vec3& f, const Vec3& t, bool with_torque,
                                                   bool on_i) {
    if (x < foreign.first) {
      if (on_i) force[x] += f; else force[x] -= f;
      if (with_torque) torque[x] += t;
    } else {
      foreign.deferred->push_back({x, with_torque, on_i ? -f : f, t});
    }
  };

  constexpr std::size_t stretch = ContactBatch::capacity;
  static_assert(stretch <= 256, "slots of a stretch are kept in bytes");
  // Every pair of the stretch: nearest-image separation, its square and the image crossed.
  int sep_image[stretch];
  double sep_x[stretch], sep_y[stretch], sep_z[stretch];
  double sep_dist2[stretch] = {};  // read in whole vectors of 16 past a short last stretch
  double sep_dist[stretch];  // wet only: the distance itself
  // The slots of the pairs touching and of those in range apart; the pairs that just left the
  // range (select_stretch).
  std::uint8_t touching_slot[stretch + stretch_selection_spare], apart_slot[stretch + stretch_selection_spare];
  std::uint32_t leaving_pair[stretch + stretch_selection_spare];
  // Distant bridges of a stretch: their capillary forces are evaluated in one loop, like the
  // contacts, then added in pair order, before the contacts' forces, as if added one by one.
  std::uint32_t bridge_pair[stretch], bridge_i[stretch], bridge_j[stretch];
  double bridge_gap[stretch], bridge_force[stretch], bridge_x[stretch], bridge_y[stretch], bridge_z[stretch],
      bridge_dist[stretch], bridge_fx[stretch], bridge_fy[stretch], bridge_fz[stretch];

  // Walk blocks from the last, each block's stretches in order: memory read forwards across a
  // whole block keeps the hardware's prefetch (a walk stretch by stretch backwards cost ~5 %,
  // blocks of 512 pairs ~10 % at N = 32 000).
  const std::size_t walk_block = pair_walk_block(pairs.size());
  for (std::size_t block_end = end; block_end > begin;) {
    const std::size_t block_begin = (block_end - 1) / walk_block * walk_block;
    for (std::size_t k0 = block_begin, k_stop = block_end; k0 < k_stop; k0 += stretch) {
      const std::size_t k1 = std::min(k_stop, k0 + stretch);
      // 1. Distances, in a loop without branches or stores that depend on an earlier pair, which
      //    the compiler vectorises.
      const std::size_t m = k1 - k0;
      for (std::size_t s = 0; s < m; ++s) {
        int image_y = 0;
        const Vec3 d = box.nearest_image_in_cell(position[pi[k0 + s]] - position[pj[k0 + s]], image_y);
        sep_x[s] = d.x;
        sep_y[s] = d.y;
        sep_z[s] = d.z;
        sep_dist2[s] = norm2(d);
        sep_image[s] = image_y;
      }
      // 2. The pairs split, without branches, into contacts, pairs in range apart, and pairs that
      //    just left the range (stretch_selection.hpp). Most listed pairs are out of range, and
      //    wet, contacts and pairs apart are about as many, all interleaved at random. Only pairs
      //    apart can end a contact or a bridge (a touching pair is always bridged: MODEL.md 3.2, a
      //    bridge forms on touching and breaks only beyond D0 >= 0), so the ends are still listed
      //    in pair order.
      const StretchSelection selected =
          select_stretch(sep_dist2, pflags + k0, m, range2, touch2, static_cast<std::uint32_t>(k0), touching_slot,
                         apart_slot, leaving_pair);
      const std::size_t n_leaving = selected.leaving, n_apart = selected.apart;
      for (std::size_t q = 0; q < n_leaving; ++q) {  // these just left the range: close what they carried
        const std::size_t k = leaving_pair[q];
        const std::uint8_t flags = pflags[k];
        if (ended) {
          if (flags & PairFlag::touching)
            ended->push_back({InteractionEnd::contact, id[pi[k]], id[pj[k]], contact_birth[k], time});
          if (flags & PairFlag::bridged)
            ended->push_back({InteractionEnd::bridge, id[pi[k]], id[pj[k]], bridge_birth[k], time});
        }
        pflags[k] = 0;
        tangential[k] = Vec3{};
        previous[k] = 0.0;
        normal_elastic[k] = normal_viscous[k] = capillary[k] = 0.0;
      }
      // Wet: many pairs in range are not touching (bridges, gaps below D0), and one vectorised loop
      // of square roots pays. It runs over the whole stretch: over the pairs in range alone,
      // through their slots, GCC vectorises it only for a stretch whose 64 pairs are all in range
      // and leaves every other stretch to scalar roots (seen in perf: 10 % of the wet pair loop).
      // Dry: only contacts need a root, taken in the batch below; the touch test on the squared
      // distance (touch2) decides exactly as h <= 0 would.
      if constexpr (wet)
        for (std::size_t s = 0; s < m; ++s) sep_dist[s] = std::sqrt(sep_dist2[s]);
      //    Contacts: their books, and the batch gathered.
      const std::size_t nc = selected.touching;
      for (std::size_t c = 0; c < nc; ++c) {
        const std::size_t s = touching_slot[c], k = k0 + s;
        const std::uint32_t i = pi[k], j = pj[k];
        const int image_y = sep_image[s];
        const Vec3 d{sep_x[s], sep_y[s], sep_z[s]};
        const std::uint8_t flags = pflags[k];
        Vec3 ft = tangential[k];
        double delta_before = previous[k];
        if (!(flags & PairFlag::touching)) {
          ft = Vec3{};
          delta_before = 0.0;
          contact_birth[k] = time;
        }
        if constexpr (wet)
          if (!(flags & PairFlag::bridged)) bridge_birth[k] = time;
        Vec3 dv = velocity[i] - velocity[j];
        dv.x -= image_y * image_velocity;
        dv.y += dilation_rate * d.y;
        const Vec3 spin_sum = spin[i] + spin[j];
        batch.pair[c] = static_cast<std::uint32_t>(k);
        batch.i[c] = i;
        batch.j[c] = j;
        batch.dx[c] = d.x;
        batch.dy[c] = d.y;
        batch.dz[c] = d.z;
        batch.dist[c] = wet ? sep_dist[s] : sep_dist2[s];  // dry: squared, rooted below
        batch.dvx[c] = dv.x;
        batch.dvy[c] = dv.y;
        batch.dvz[c] = dv.z;
        batch.wx[c] = spin_sum.x;
        batch.wy[c] = spin_sum.y;
        batch.wz[c] = spin_sum.z;
        batch.ftx[c] = ft.x;
        batch.fty[c] = ft.y;
        batch.ftz[c] = ft.z;
        batch.previous[c] = delta_before;
        pflags[k] = flags | PairFlag::touching | (wet ? PairFlag::bridged : 0);
      }
      for (std::size_t c = 0; c < nc; ++c) batch.capillary[c] = contact_capillary;
      //    Pairs apart: contacts that ended, bridges that formed, held or broke, distant bridges.
      std::size_t nb = 0;
      for (std::size_t u = 0; u < n_apart; ++u) {
        const std::size_t s = apart_slot[u], k = k0 + s;
        const std::uint32_t i = pi[k], j = pj[k];
        std::uint8_t flags = pflags[k];
        if (flags & PairFlag::touching) {
          if (ended)
            ended->push_back({InteractionEnd::contact, id[i], id[j], contact_birth[k], time});
          tangential[k] = Vec3{};
          previous[k] = 0.0;
          normal_elastic[k] = normal_viscous[k] = 0.0;
          flags &= static_cast<std::uint8_t>(~PairFlag::touching);
        }
        if constexpr (wet) {
          const double dist = sep_dist[s];
          const double h = dist - a;
          const bool was_bridged = flags & PairFlag::bridged;
          const bool bridged = bridge_rule.bridged_after(was_bridged, h);
          if (bridged) {
            if (!was_bridged) bridge_birth[k] = time;
            flags |= PairFlag::bridged;
          } else if (was_bridged) {
            if (ended)
              ended->push_back({InteractionEnd::bridge, id[i], id[j], bridge_birth[k], time});
            flags &= static_cast<std::uint8_t>(~PairFlag::bridged);
            capillary[k] = 0.0;  // on every step: a later recorded one writes only bridged pairs'
          }
          if (bridged) {  // a distant bridge: its force comes after this pass
            bridge_pair[nb] = static_cast<std::uint32_t>(k);
            bridge_i[nb] = i;
            bridge_j[nb] = j;
            bridge_gap[nb] = h;
            bridge_dist[nb] = dist;
            bridge_x[nb] = sep_x[s];
            bridge_y[nb] = sep_y[s];
            bridge_z[nb] = sep_z[s];
            ++nb;
          }
        } else {
          (void)capillary_law;
        }
        pflags[k] = flags;
      }

      if constexpr (wet) {
        for (std::size_t b = 0; b < nb; ++b) bridge_force[b] = capillary_law.force(bridge_gap[b]);  // vectorised
        if (record_force_parts)
          for (std::size_t b = 0; b < nb; ++b) capillary[bridge_pair[b]] = bridge_force[b];
        for (std::size_t b = 0; b < nb; ++b) {  // a distant bridge pulls along n only: no torque
          const double fcap = bridge_force[b];
          const Vec3 d{bridge_x[b], bridge_y[b], bridge_z[b]};
          const Vec3 f = fcap * (d * (1.0 / bridge_dist[b]));
          bridge_fx[b] = f.x;
          bridge_fy[b] = f.y;
          bridge_fz[b] = f.z;
          if constexpr (deferring) {
            add_share(bridge_i[b], f, Vec3{}, false, true);
            add_share(bridge_j[b], f, Vec3{}, false, false);
          } else {
            force[bridge_i[b]] += f;
            force[bridge_j[b]] -= f;
          }
        }
        if (nb > 0) add_pair_virials(nb, bridge_fx, bridge_fy, bridge_fz, bridge_x, bridge_y, bridge_z, virial);
      }
      batch.size = nc;
      if constexpr (!wet)
        for (std::size_t c = 0; c < nc; ++c) batch.dist[c] = std::sqrt(batch.dist[c]);  // vectorised
      for (std::size_t c = 0; c < nc; ++c)  // in pair order: the first deepest contact, as one by one
        if (a - batch.dist[c] > largest_deflection) {
          largest_deflection = a - batch.dist[c];
          deepest_pair = batch.pair[c];
        }
      evaluate_contacts(contact, dt, batch, virial);

      for (std::size_t c = 0; c < nc; ++c) {
        const std::size_t p = batch.pair[c];
        const std::uint32_t i = batch.i[c], j = batch.j[c];
        tangential[p] = Vec3{batch.ftx[c], batch.fty[c], batch.ftz[c]};
        previous[p] = batch.previous[c];
        const Vec3 f{batch.fx[c], batch.fy[c], batch.fz[c]};
        const Vec3 t{batch.tx[c], batch.ty[c], batch.tz[c]};
        if constexpr (deferring) {
          add_share(i, f, t, true, true);
          add_share(j, f, t, true, false);
        } else {
          force[i] += f;
          torque[i] += t;
          force[j] -= f;
          torque[j] += t;
        }
      }
      // A pair's parts are zero whenever it is neither touching nor bridged: they are cleared on
      // every step where a contact or a bridge ends (or the pair leaves the range), recorded or
      // not. So a recorded step, which writes those of the contacts and distant bridges, leaves
      // every pair's parts those of that step.
      if (record_force_parts)
        for (std::size_t c = 0; c < nc; ++c) {
          const std::size_t p = batch.pair[c];
          normal_elastic[p] = batch.normal_elastic[c];
          normal_viscous[p] = batch.normal_viscous[c];
          if constexpr (wet) capillary[p] = batch.capillary[c];
        }
      if (stretch_virials)
        stretch_virials->push_back(virial);
      else
        virial_so_far += virial;
      virial = BatchVirial{};
    }
    block_end = block_begin;
  }
  result.largest_deflection = largest_deflection;
  result.deepest_pair = deepest_pair;
  if (!stretch_virials) add_virial(result.virial, virial_so_far);
}

/// The whole pair loop on one thread, adding into grains.force and grains.torque.
template <class Law>
void compute_pair_forces(const PairLoopInput& in, const Law& law, const LeesEdwardsCell& cell,
                         Particles& grains, PairStore& pairs, InteractionEvents& events,
                         PairLoopResult& result) {
  result = PairLoopResult{};
  pair_forces_range(in, law, cell, grains, pairs, 0, pairs.size(), grains.force.data(), grains.torque.data(),
                    events.enabled ? &events.ended : nullptr, result);
}

}  // namespace wetgran
