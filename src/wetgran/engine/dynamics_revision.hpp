#pragma once
// The revision of the engine's dynamics: what a step does to the state, and what a packing is.
#include <cstdint>

namespace wetgran {

/// Raised by every change of the dynamics: a force law, the integrator, the servo, the
/// Lees-Edwards rules, the packing protocol. Round-off changes leave it alone (the order of a sum,
/// another compiler, -march; the thread count changes no bit): the chaos amplifies them into
/// another trajectory of the same dynamics, a statistically equivalent run, as a resume on
/// another machine is.
/// Checkpoints and summaries carry it: a run continued by an engine of another revision would
/// splice two dynamics into one trajectory, so wetgran refuses that resume, and a sweep can tell
/// which finished runs were made by the current dynamics.
///   1  2026-12-12: the Lees-Edwards mean flow follows the servo's rescaling; the packing holds
///      its volume near P (docs/model-notes.md). Checkpoints of format 1 are read as revision 1.
inline constexpr std::uint32_t dynamics_revision = 1;

}  // namespace wetgran
