// Seeded randomness that is the same on every standard library and every thread count.
//
// Every random stream of a run is derived from (seed, variant index, stream id) alone, never from
// a thread's position in a pool or from a shared generator, so run k of a batch draws the same
// numbers whichever thread runs it and whatever ran before.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace flcgen::sim {

// splitmix64's finaliser over (seed, index): neighbouring indices give unrelated seeds. tuning/simulator
// uses it too, so a trial there and a variant here agree.
inline std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t index) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + index + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// What a stream is for; each purpose has its own stream so that, say, adding sensor noise does
// not change which parameter perturbations a variant gets.
enum class Stream : std::uint64_t {
  kParameters = 0,
  kSensorNoise = 1,
  kProcessNoise = 2,
  kSignalNoise = 16,  // + the signal's index among the run's disturbances
};

inline std::uint64_t stream_seed(std::uint64_t seed, int variant, Stream stream, int offset = 0) {
  return mix_seed(mix_seed(seed, static_cast<std::uint64_t>(variant)),
                  static_cast<std::uint64_t>(stream) + static_cast<std::uint64_t>(offset));
}

// Standard normal deviates by Box-Muller on mt19937_64 (std::normal_distribution's algorithm is
// left to the library, which would make seeded runs differ between standard libraries). tuning/simulator
// draws its noise from it too.
class NormalNoise {
 public:
  explicit NormalNoise(std::uint64_t seed = 0) : engine_(seed) {}

  // sigma * N(0, 1); a zero sigma draws nothing, so a noise-free channel leaves the stream alone.
  double operator()(double sigma) {
    if (sigma == 0.0) return 0.0;
    if (has_spare_) {
      has_spare_ = false;
      return sigma * spare_;
    }
    const double u1 = uniform_open(), u2 = uniform_open();
    const double r = std::sqrt(-2.0 * std::log(u1)), angle = 6.283185307179586 * u2;
    spare_ = r * std::sin(angle);
    has_spare_ = true;
    return sigma * r * std::cos(angle);
  }

 private:
  double uniform_open() { return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53; }
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

// Which plant a run uses: the parameters as written, or a seeded perturbation of them. Noise is
// drawn from streams of (seed, index) either way.
struct Variant {
  std::uint64_t seed = 1;
  int index = 0;
  bool perturbed = false;

  static Variant nominal(std::uint64_t seed = 1, int index = 0) { return {seed, index, false}; }
  static Variant trial(std::uint64_t seed, int index) { return {seed, index, true}; }
};

}  // namespace flcgen::sim
