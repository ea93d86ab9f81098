// Compiler stage: sample times. Inherited rates are resolved from the blocks that drive them, the base period is
// checked (or taken as the gcd of all rates), and the rate table, final tick and log period are set.

#include <algorithm>
#include <limits>

#include "runtime/graph_compiler.h"

namespace trellis::compiling {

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
    for (const CompiledBlock& cb : g_->blocks) {
      if (cb.sample_time.kind != Kind::Periodic) continue;
      Rational r = base ? gcd(*base, cb.sample_time.period) : cb.sample_time.period;
      if (!cb.sample_time.offset.is_zero()) r = gcd(r, cb.sample_time.offset);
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
  // greatest common rate of their periodic drivers, else constant. Blocks in loops of inherited blocks take the
  // rate of the drivers that are known.
  for (int pass = 0; pass < 2; ++pass) {
    for (bool changed = true; changed;) {
      changed = false;
      for (int b = 0; b < n; ++b) {
        CompiledBlock& cb = g_->blocks[b];
        if (cb.sample_time.kind != Kind::Inherited) continue;
        bool continuous = false, unknown = false;
        std::optional<Rational> common;
        for (int w : writers_of(b)) {
          const SampleTime& st = g_->blocks[w].sample_time;
          if (st.kind == Kind::Continuous) continuous = true;
          else if (st.kind == Kind::Inherited) unknown = true;
          else if (st.kind == Kind::Periodic) {
            Rational r = common ? gcd(*common, st.period) : st.period;
            if (!st.offset.is_zero()) r = gcd(r, st.offset);
            common = r;
          }
        }
        if (continuous) cb.sample_time = SampleTime::continuous();
        else if (unknown && pass == 0) continue;
        else if (common) cb.sample_time = SampleTime::periodic(*common);
        else if (!unknown) cb.sample_time = SampleTime::constant();
        else continue;
        changed = true;
      }
    }
  }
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
      Rational r = common ? gcd(*common, cb.sample_time.period) : cb.sample_time.period;
      if (!cb.sample_time.offset.is_zero()) r = gcd(r, cb.sample_time.offset);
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
    const auto p = exact_quotient(cb.sample_time.period, *base);
    const auto o = exact_quotient(cb.sample_time.offset, *base);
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
  const Rational ticks = g_->duration / *base;
  g_->final_tick = g_->runs_forever ? std::numeric_limits<std::int64_t>::max() - 1 : ticks.num / ticks.den;
  if (log_period_setting_) {
    const auto every = exact_quotient(*log_period_setting_, *base);
    if (!every) sink_.error(log_period_loc_, "log.period must be a whole multiple of the base period " + base->to_string() + " s");
    else g_->log_every_ticks = *every;
  }
}

}  // namespace trellis::compiling
