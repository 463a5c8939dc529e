// Owns how one seed becomes many: every generator of a solve (each thread's samples, each leg of
// the direct search, the direct search's poses, each handoff's route) draws from a seed derived
// from the solve's own, so that the same seed gives the same plan, and derived seeds differ in
// every bit even when the seeds they come from are neighbours.
#pragma once

namespace nr {

// Knuth's multiplicative hash constant (2^32 divided by the golden ratio): multiplying by it
// spreads consecutive seeds over all 32 bits.
inline constexpr unsigned kSeedSpread = 2654435761u;
// A second odd spreading constant (xxHash's PRIME32_2), so that the direct search's poses never
// draw from a generator seeded like the threads' samples.
inline constexpr unsigned kDirectPoseSpread = 2246822519u;
// The multiplier that folds a list of numbers into one hash or seed (a prime past 10^6).
inline constexpr unsigned kFoldMultiplier = 1000003u;

// Seed `i` of those derived from `seed` (arithmetic modulo 2^32).
inline unsigned derivedSeed(unsigned seed, unsigned i) { return seed * kSeedSpread + i; }

}  // namespace nr
