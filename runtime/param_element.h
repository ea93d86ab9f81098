#pragma once
// Element overrides applied to a parameter's checked value: one element of a vector, one row of a matrix, or one
// entry of a row, by column number or by the field names its declaration gives (ParamSpec::columns).
// docs/yaml-reference.md, "Overrides".

#include <string>

#include "runtime/graph_spec.h"
#include "runtime/param.h"

namespace trellis {

// Sets the element `e.element` of `value` (a checked value of `spec`) to `e.value`, which is checked as the
// parameter's elements are (a finite real in the parameter's range; a whole row of the row's size, as a list or
// as a map of every field). False, with the reason in `why`, when the element does not exist (an index out of
// range, an unknown field, an element of a parameter that is not a list) or the value does not fit.
bool apply_element_override(const ParamSpec& spec, ParamValue& value, const ElementOverride& e, std::string& why);

}  // namespace trellis
