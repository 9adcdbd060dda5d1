// Random streams that a run can repeat: every stream is named by the run's seed and a slot
// (SeedOf(seed, tag, index...)), never by which process or thread draws from it.
//
// StreamRng is counter-based (SplitMix64): the k-th number of a stream is a pure function of
// (its seed, k), so a stream is resumed from its position alone — an actor that takes over a
// rollout slot from another continues it exactly. A UniformRandomBitGenerator for the standard
// distributions. SeedOf mixes a seed with tags and indices into the seed of a sub-stream.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <limits>

namespace clrvis {

// SplitMix64's finaliser: a bijective mix of 64 bits.
inline uint64_t Mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// The seed of the sub-stream `tag` (a short ASCII name, e.g. "rollout") with these indices of
// the stream `seed`; distinct tags and indices give unrelated streams.
inline uint64_t SeedOf(uint64_t seed, const char* tag, std::initializer_list<uint64_t> indices) {
  uint64_t h = Mix64(seed ^ 0x6a09e667f3bcc908ull);
  for (const char* c = tag; *c != '\0'; ++c) h = Mix64(h ^ static_cast<uint8_t>(*c));
  for (uint64_t i : indices) h = Mix64(h + 0x9e3779b97f4a7c15ull + i);
  return h;
}

class StreamRng {
 public:
  using result_type = uint64_t;
  explicit StreamRng(uint64_t seed = 0, uint64_t position = 0) : seed_(seed), position_(position) {}

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<uint64_t>::max(); }
  result_type operator()() { return Mix64(seed_ + 0x9e3779b97f4a7c15ull * ++position_); }

  uint64_t seed() const { return seed_; }
  // numbers drawn so far
  uint64_t position() const { return position_; }

 private:
  uint64_t seed_;
  uint64_t position_;
};

}  // namespace clrvis
