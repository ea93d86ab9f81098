#include "apps/trellis/sweep/sampling.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace trellis::sweep {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A counter-based stream of uniform numbers in (0, 1): draw i of stream `stream` of run seed `seed`.
class Stream {
 public:
  Stream(std::uint64_t seed, std::uint64_t stream) : key_(splitmix64(seed ^ splitmix64(stream + 1))) {}
  double next() {
    const std::uint64_t bits = splitmix64(key_ + counter_++) >> 11;  // 53 bits
    return (static_cast<double>(bits) + 0.5) * 0x1.0p-53;
  }

 private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

constexpr int kMaxRejections = 100000;

double draw(const Distribution& d, Stream& s) {
  using Kind = Distribution::Kind;
  switch (d.kind) {
    case Kind::Uniform: return d.low + (d.high - d.low) * s.next();
    case Kind::Integer: {
      const double span = d.high - d.low + 1;
      return d.low + std::min(span - 1, std::floor(span * s.next()));
    }
    case Kind::Normal:
      for (int i = 0; i < kMaxRejections; ++i) {
        // Box-Muller, one of the pair.
        const double value = d.mean + d.std_dev * std::sqrt(-2.0 * std::log(s.next())) * std::cos(2.0 * M_PI * s.next());
        if (!d.bounded || (value >= d.low && value <= d.high)) return value;
      }
      throw std::runtime_error("no normal draw fell within the bounds in " + std::to_string(kMaxRejections) + " tries");
    default: throw std::logic_error("draw(): not a numeric distribution");
  }
}

// The grid index of each grid parameter for grid point g (the last grid parameter fastest).
std::vector<std::size_t> grid_indices(const Campaign& c, std::int64_t g) {
  std::vector<std::size_t> index(c.vary.size(), 0);
  for (std::size_t i = c.vary.size(); i-- > 0;) {
    if (c.vary[i].distribution.kind != Distribution::Kind::Grid) continue;
    const auto n = static_cast<std::int64_t>(c.vary[i].distribution.values.size());
    index[i] = static_cast<std::size_t>(g % n);
    g /= n;
  }
  return index;
}

}  // namespace

std::uint64_t run_seed(std::uint64_t campaign_seed, std::int64_t k) {
  return splitmix64(splitmix64(campaign_seed) ^ static_cast<std::uint64_t>(k)) >> 11;
}

std::string number_text(double value) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, value);
  return std::string(text, end);
}

double normal_mass(double mean, double std_dev, double low, double high) {
  const double z_low = (low - mean) / (std_dev * std::sqrt(2.0));
  const double z_high = (high - mean) / (std_dev * std::sqrt(2.0));
  return 0.5 * (std::erfc(z_low) - std::erfc(z_high));
}

std::vector<std::string> values_of_run(const Campaign& c, std::int64_t k) {
  const std::uint64_t seed = run_seed(c.seed, k);
  const std::vector<std::size_t> grid = grid_indices(c, k / c.samples);
  std::vector<std::string> text(c.vary.size());
  std::vector<double> number(c.vary.size(), 0.0);
  // Relative parameters add to one listed before them (load_campaign checks the order), so one pass suffices.
  for (std::size_t i = 0; i < c.vary.size(); ++i) {
    const Distribution& d = c.vary[i].distribution;
    Stream stream(seed, i);
    switch (d.kind) {
      case Distribution::Kind::Grid: text[i] = d.values[grid[i]]; continue;
      case Distribution::Kind::Choice: {
        const auto n = d.values.size();
        text[i] = d.values[std::min(n - 1, static_cast<std::size_t>(std::floor(static_cast<double>(n) * stream.next())))];
        continue;
      }
      case Distribution::Kind::Relative:
        number[i] = number[static_cast<std::size_t>(d.relative_to)] + draw(*d.offset, stream);
        break;
      default: number[i] = draw(d, stream);
    }
    text[i] = d.kind == Distribution::Kind::Integer ? std::to_string(static_cast<std::int64_t>(number[i]))
                                                      : number_text(number[i]);
  }
  return text;
}

std::vector<std::string> assignments_of_run(const Campaign& c, std::int64_t k) {
  std::vector<std::string> sets = c.sets;
  const std::vector<std::string> values = values_of_run(c, k);
  for (std::size_t i = 0; i < c.vary.size(); ++i) sets.push_back(c.vary[i].path + "=" + values[i]);
  if (c.sets_derived_seed()) sets.push_back(c.seed_path + "=" + std::to_string(run_seed(c.seed, k)));
  return sets;
}

}  // namespace trellis::sweep
