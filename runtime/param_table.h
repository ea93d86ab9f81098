// A law's parameter struct bound to the declarations of its fields.
//
// A law of the paper keeps its parameters in a plain struct (CbfParams, TrackingGains, ...) whose member
// initializers are the defaults (the paper's tables). The struct publishes, as P::param_table(), one row per field:
// the member it fills and its ParamSpec (kind, unit, default read from P{}, valid range, doc). That row is the
// field's only declaration:
//   - a block wrapper makes its registry entry from it (append_param_specs), so the loader checks each range once,
//     when the graph is compiled, and reads the checked values back into the struct (read_fields);
//   - code that fills the struct by hand (unit tests, benchmarks) checks it with check_params(), which gives the
//     loader's words for a value out of range.
// The struct's validate(), where it has one, keeps only what one range cannot say (cross-field checks such as
// e_max > a, an enum's value).
//
// Load-time code only: it allocates and looks names up, which the laws and the block hooks never do.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "runtime/param.h"

namespace trellis {

template <class P>
struct FieldParam {
  double P::*member;
  ParamSpec spec;  // Real, or Integer for a field that holds a whole number
};

template <class P>
using ParamTable = std::vector<FieldParam<P>>;

// A table row for a real field, its default taken from P's member initializer:
//   real_field(&CbfParams::K, "K", "1/s", Interval::at_least(0), "barrier growth constant of J = K B + C, Eq. (31)")
template <class P>
FieldParam<P> real_field(double P::*member, std::string name, std::string unit, Interval range, std::string doc) {
  return {member, param::real(std::move(name), P{}.*member, std::move(unit), std::move(doc)).in(range)};
}

// A table row for a field that holds a whole number (kept as a double by the law).
template <class P>
FieldParam<P> integer_field(double P::*member, std::string name, Interval range, std::string doc) {
  return {member, param::integer(std::move(name), static_cast<std::int64_t>(P{}.*member), std::move(doc)).in(range)};
}

// The declarations of P's fields for a block's registry entry, appended to `specs`. A block whose defaults differ
// from the law's (shared.blend's k_s) passes its own `defaults`.
template <class P>
void append_param_specs(std::vector<ParamSpec>& specs, const P& defaults = P{}) {
  for (const FieldParam<P>& f : P::param_table()) {
    ParamSpec spec = f.spec;
    const double fallback = defaults.*(f.member);
    if (spec.kind == ParamKind::Integer) spec.default_value = static_cast<std::int64_t>(fallback);
    else spec.default_value = fallback;
    specs.push_back(std::move(spec));
  }
}

template <class P>
std::vector<ParamSpec> param_specs(const P& defaults = P{}) {
  std::vector<ParamSpec> specs;
  append_param_specs(specs, defaults);
  return specs;
}

// Fills P's fields from a block's parameters, which the loader has checked against the same declarations.
template <class P>
void read_fields(const Params& p, P& out) {
  for (const FieldParam<P>& f : P::param_table()) {
    out.*(f.member) = f.spec.kind == ParamKind::Integer ? static_cast<double>(p.integer(f.spec.name))
                                                         : p.real(f.spec.name);
  }
}

// For a struct filled in C++: every field that its declaration rejects, in table order, then the law's
// cross-field findings (P::validate(), for a law that has any). Empty when the struct is valid.
template <class P>
ParamErrors check_params(const P& params) {
  ParamErrors errors;
  for (const FieldParam<P>& f : P::param_table()) {
    const double v = params.*(f.member);
    if (!f.spec.admits(v)) errors.emplace_back(f.spec.name, f.spec.out_of_range(v));
  }
  if constexpr (requires { params.validate(); }) {
    for (ParamError& e : params.validate()) errors.push_back(std::move(e));
  }
  return errors;
}

// Throws the first error with every message, so that the loader points at the first field named.
inline void throw_first(const ParamErrors& errors) {
  if (errors.empty()) return;
  std::string message;
  for (std::size_t i = 0; i < errors.size(); ++i) message += (i ? "; " : "") + std::string(errors[i].what());
  throw ParamError(errors.front().param(), message);
}

}  // namespace trellis
