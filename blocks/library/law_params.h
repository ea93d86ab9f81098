// Private helper of the paper's block wrappers (*_block.cpp under blocks/{control,safety,shared,hmi,reference}):
// turns a law's constexpr FieldSpec table (blocks/library/params.h) into runtime parameter declarations, reads the
// checked values back into the law's parameter struct, and reports the law's own validate() findings (cross-field
// checks such as e_max > a) as a ParamError that names the field, so the loader points at the offending value.
// Load-time code only: it allocates and looks names up, which the hooks never do.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "blocks/library/params.h"
#include "runtime/param.h"

namespace trellis::wrappers {

// The runtime interval of a law's interval (same fields, same meaning).
inline Interval interval_of(const laws::Interval& r) { return Interval{r.lo, r.hi, r.lo_open, r.hi_open}; }

// One real parameter per row of a law's field table, with the default taken from `defaults` (the law's own
// defaults, i.e. the paper's tables), its unit, range and doc string.
template <class P, std::size_t N>
void append_real_params(std::vector<ParamSpec>& specs, const std::array<laws::FieldSpec<P>, N>& table,
                        const P& defaults = P{}) {
  for (const auto& f : table) {
    specs.push_back(param::real(f.name, defaults.*(f.member), f.unit, f.doc).in(interval_of(f.range)));
  }
}

// Reads every row of the table from the checked parameters into `out`.
template <class P, std::size_t N>
void read_real_params(const Params& p, const std::array<laws::FieldSpec<P>, N>& table, P& out) {
  for (const auto& f : table) out.*(f.member) = p.real(f.name);
}

// Throws ParamError for the first finding of the law's validate(), with every finding in the message.
template <class P>
void throw_if_invalid(const P& params) {
  const laws::ParamErrors errors = params.validate();
  if (errors.empty()) return;
  std::string message;
  for (std::size_t i = 0; i < errors.size(); ++i) message += (i ? "; " : "") + errors[i].message;
  throw ParamError(errors.front().field, message);
}

}  // namespace trellis::wrappers
