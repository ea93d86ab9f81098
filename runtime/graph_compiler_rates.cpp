// Compiler stage: sample times. Inherited rates are resolved from the blocks that drive them, the base period is
// checked (or taken as the gcd of all rates), and the rate table, final tick and log period are set.

#include <algorithm>
#include <deque>
#include <limits>
#include <stdexcept>

#include "runtime/graph_compiler.h"

namespace trellis::compiling {
namespace {

// The greatest common rate of `common` (none: no rate yet) and a periodic sample time, period and offset; nothing
// when the exact arithmetic overflows 64 bits (periods whose denominators have a huge least common multiple).
std::optional<Rational> common_rate(const std::optional<Rational>& common, const SampleTime& st) {
  try {
    Rational r = common ? gcd(*common, st.period) : st.period;
    if (!st.offset.is_zero()) r = gcd(r, st.offset);
    return r;
  } catch (const std::overflow_error&) {
    return std::nullopt;
  }
}

// How many times `q` fits in `a`: nothing when not a whole number; when more than 64 bits hold, `overflow` is set.
std::optional<std::int64_t> ticks_of(Rational a, Rational q, bool& overflow) {
  try {
    return exact_quotient(a, q);
  } catch (const std::overflow_error&) {
    overflow = true;
    return std::nullopt;
  }
}

}  // namespace

SourceLoc Compiler::sample_time_loc(int b) const {
  const BlockSpec& spec = spec_.blocks[b];  // the compiler builds one block per spec, in order
  return spec.sample_time ? spec.sample_time->loc : spec.loc;
}

void Compiler::report_rate_overflow(int b, const std::optional<Rational>& common) {
  const CompiledBlock& cb = g_->blocks[b];
  sink_.error(sample_time_loc(b), "sample time " + cb.sample_time.str() + " of block '" + cb.name +
                                      "' has no common base period with " +
                                      (common ? "the rates before it (" + common->to_string() + " s)" : std::string("itself")) +
                                      " that exact 64-bit arithmetic can hold; use periods with smaller denominators");
}

void Compiler::resolve_sample_times() {
  using Kind = SampleTime::Kind;
  const int n = static_cast<int>(g_->blocks.size());
  auto writers_of = [&](int b) {
    std::vector<int> w;
    for (int writer : g_->blocks[b].in_writer)
      if (writer >= 0) w.push_back(writer);
    return w;
  };
  // The base period: set in the clock, or the greatest common divisor of every explicit rate and offset.
  std::optional<Rational> base = base_period_setting_;
  if (!base) {
    for (int b = 0; b < n; ++b) {
      const CompiledBlock& cb = g_->blocks[b];
      if (cb.sample_time.kind != Kind::Periodic) continue;
      const auto r = common_rate(base, cb.sample_time);
      if (!r) {
        report_rate_overflow(b, base);
        return;
      }
      base = r;
    }
  }
  const bool has_continuous = std::any_of(g_->blocks.begin(), g_->blocks.end(), [](const CompiledBlock& b) {
    return b.sample_time.kind == Kind::Continuous;
  });
  // Inherited blocks that nothing drives (sources such as a step or a sine) run at the base rate, as in Simulink.
  for (int b = 0; b < n; ++b) {
    CompiledBlock& cb = g_->blocks[b];
    if (cb.sample_time.kind != Kind::Inherited || !writers_of(b).empty()) continue;
    if (!base) {
      sink_.error(cb.loc, "block '" + cb.name + "' has no inputs and an inherited sample time, so it runs at the base "
                          "rate, but the graph has none: set clock.base_period, or this block's 'sample_time'");
      continue;
    }
    cb.sample_time = SampleTime::periodic(*base);
  }
  // Inherited blocks take the rate of what drives them: continuous if anything continuous drives them, else the
  // greatest common rate of their periodic drivers, else constant. First a worklist settles each block once all of
  // its drivers are known (linear in the graph's size); then blocks in loops of inherited blocks take the rate of
  // the drivers that are known.
  // Settles block b from its drivers; with `guess`, drivers still unknown are left out. False when it cannot yet,
  // or when the rates overflow (reported).
  bool overflowed = false;
  auto settle = [&](int b, bool guess) {
    CompiledBlock& cb = g_->blocks[b];
    bool continuous = false, unknown = false;
    std::optional<Rational> common;
    for (int w : writers_of(b)) {
      const SampleTime& st = g_->blocks[w].sample_time;
      if (st.kind == Kind::Continuous) continuous = true;
      else if (st.kind == Kind::Inherited) unknown = true;
      else if (st.kind == Kind::Periodic) {
        const auto r = common_rate(common, st);
        if (!r) {
          report_rate_overflow(w, common);
          overflowed = true;
          return false;
        }
        common = r;
      }
    }
    if (continuous) cb.sample_time = SampleTime::continuous();
    else if (unknown && !guess) return false;
    else if (common) cb.sample_time = SampleTime::periodic(*common);
    else if (!unknown) cb.sample_time = SampleTime::constant();
    else return false;
    return true;
  };
  std::vector<std::vector<int>> readers(n);
  for (int b = 0; b < n; ++b)
    for (int writer : g_->blocks[b].in_writer)
      if (writer >= 0) readers[writer].push_back(b);
  std::deque<int> waiting;
  for (int b = 0; b < n; ++b)
    if (g_->blocks[b].sample_time.kind == Kind::Inherited) waiting.push_back(b);
  while (!waiting.empty() && !overflowed) {
    const int b = waiting.front();
    waiting.pop_front();
    if (g_->blocks[b].sample_time.kind != Kind::Inherited || !settle(b, false)) continue;
    for (int r : readers[b])
      if (g_->blocks[r].sample_time.kind == Kind::Inherited) waiting.push_back(r);
  }
  for (bool changed = !overflowed; changed;) {
    changed = false;
    for (int b = 0; b < n && !overflowed; ++b)
      if (g_->blocks[b].sample_time.kind == Kind::Inherited && settle(b, true)) changed = true;
  }
  if (overflowed) return;
  std::optional<Rational> common;
  for (int b = 0; b < n; ++b) {
    CompiledBlock& cb = g_->blocks[b];
    if (cb.sample_time.kind == Kind::Inherited) {
      sink_.error(cb.loc, "cannot infer a sample time for block '" + cb.name + "' (its inputs form a loop of inherited "
                          "sample times); set 'sample_time'");
    } else if (cb.sample_time.kind == Kind::Constant &&
               (cb.decl.discrete_states() > 0 || cb.decl.discrete_states_of_input() >= 0)) {
      sink_.error(cb.loc, "block '" + cb.name + "' has discrete states but only constant inputs, so it would never "
                          "update; set its 'sample_time'");
    } else if (cb.sample_time.kind == Kind::Periodic) {
      const auto r = common_rate(common, cb.sample_time);
      if (!r) {
        report_rate_overflow(b, common);
        return;
      }
      common = r;
    }
  }
  if (!base) {
    if (common) {
      base = *common;
    } else {
      sink_.error({spec_.file, 1, 1}, std::string("the graph has no periodic blocks, so clock.base_period (the major "
                                                  "step") + (has_continuous ? " of the continuous solver" : "") +
                                          " must be set, e.g. 'clock: {base_period: 0.01}'");
      return;
    }
  }
  g_->base_period = *base;
  for (int b = 0; b < n; ++b) {
    CompiledBlock& cb = g_->blocks[b];
    if (cb.sample_time.kind != Kind::Periodic) continue;
    bool overflow = false;
    const auto p = ticks_of(cb.sample_time.period, *base, overflow);
    const auto o = ticks_of(cb.sample_time.offset, *base, overflow);
    if (overflow) {
      sink_.error(sample_time_loc(b), "sample time " + cb.sample_time.str() + " of block '" + cb.name +
                                          "' is more than 2^63 base periods of " + base->to_string() + " s");
      continue;
    }
    if (!p || !o) {
      sink_.error(cb.loc, "sample time " + cb.sample_time.str() + " of block '" + cb.name +
                              "' is not a whole multiple of clock.base_period " + base->to_string() + " s");
      continue;
    }
    auto same = [&](const Rate& r) { return r.period == cb.sample_time.period && r.offset == cb.sample_time.offset; };
    auto it = std::find_if(g_->rates.begin(), g_->rates.end(), same);
    if (it == g_->rates.end()) {
      g_->rates.push_back({cb.sample_time.period, cb.sample_time.offset, *p, *o});
      it = g_->rates.end() - 1;
    }
    cb.rate = static_cast<int>(it - g_->rates.begin());
  }
  if (!g_->runs_forever) {
    try {
      const Rational ticks = g_->duration / *base;
      g_->final_tick = ticks.num / ticks.den;
    } catch (const std::overflow_error&) {
      const auto duration = spec_.clock.find("duration");
      sink_.error(duration == spec_.clock.end() ? SourceLoc{spec_.file, 1, 1} : duration->second.loc,
                  "clock.duration " + g_->duration.to_string() + " s is more than 2^63 base periods of " +
                      base->to_string() + " s; a run counts its ticks in 64 bits");
    }
  } else {
    g_->final_tick = std::numeric_limits<std::int64_t>::max() - 1;
  }
  if (log_period_setting_) {
    bool overflow = false;
    const auto every = ticks_of(*log_period_setting_, *base, overflow);
    if (!every) sink_.error(log_period_loc_, "log.period must be a whole multiple of the base period " + base->to_string() + " s");
    else g_->log_every_ticks = *every;
  }
}

}  // namespace trellis::compiling
