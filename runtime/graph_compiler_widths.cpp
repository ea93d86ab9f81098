// Compiler stage: port widths and layouts. Inherited widths (and the layouts that go with them) follow the wires
// until nothing changes; a wire's selection by name is resolved once its source's layout is known. Then every
// wire's width is checked against its input, structured inputs against the layout they are wired to, and
// unconnected inputs are reported (optional ones read zeros).

#include "runtime/graph_compiler.h"

namespace trellis::compiling {

// Resolves the wire's selection in its source port once the source's width and layout are known. False (and
// reported) when the selection is not in the port.
bool Compiler::resolve_wire(Wire& w) {
  const CompiledBlock& src = g_->blocks[w.from_block];
  const PortRef& from = w.spec->from;
  std::string why;
  const auto sel = select_in(src.out_layout[w.from_port], src.out_width[w.from_port], w.begin, w.end, from.record,
                             from.field, why);
  if (!sel) {
    sink_.error(from.loc, (from.named() ? "'" : "element selection '") + from.str() + "' " + why);
    return false;
  }
  w.begin = sel->begin;
  w.end = sel->end;
  w.layout = sel->layout;
  w.resolved = true;
  g_->blocks[w.to_block].in_layout[w.to_port] = w.layout;
  return true;
}

// A structured input wired to a structured output of another shape. Unstructured producers are not judged here
// (the consumer's check() sees their width), so that a plain vector, e.g. from a constant, still feeds it.
void Compiler::check_layouts() {
  for (const Wire& w : wires_) {
    if (!w.resolved || failed_[w.to_block]) continue;
    const CompiledBlock& dst = g_->blocks[w.to_block];
    const SignalLayout& expected = dst.decl.inputs()[w.to_port].layout;
    if (!expected.structured() || !w.layout.structured() || expected.same_shape(w.layout)) continue;
    sink_.error(w.spec->to.loc, "layout mismatch: '" + w.spec->from.str() + "' carries " + w.layout.str() +
                                    " but input '" + w.spec->to.str() + "' of " + dst.type->name + " expects " +
                                    expected.str());
  }
}

void Compiler::resolve_widths() {
  // An optional input of inherited width that nothing drives is absent: 0 wide (check_inputs() reports an output
  // that would take its width from it).
  for (CompiledBlock& b : g_->blocks) {
    for (std::size_t i = 0; i < b.in_width.size(); ++i)
      if (b.in_writer[i] < 0 && b.in_width[i] < 0 && b.decl.inputs()[i].optional) b.in_width[i] = 0;
  }
  std::vector<bool> slice_reported(wires_.size(), false);
  auto input_resolved = [&](const CompiledBlock& b, int input) {
    for (const Wire& w : wires_)
      if (&g_->blocks[w.to_block] == &b && w.to_port == input) return w.resolved;
    return false;
  };
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < wires_.size(); ++i) {
      Wire& w = wires_[i];
      const int source_width = g_->blocks[w.from_block].out_width[w.from_port];
      if (source_width < 0 || slice_reported[i] || w.resolved) continue;
      if (!resolve_wire(w)) {
        slice_reported[i] = true;
        failed_[w.to_block] = true;  // its width cannot be known: say nothing more about it
        continue;
      }
      changed = true;
      int& dst = g_->blocks[w.to_block].in_width[w.to_port];
      if (dst < 0) dst = w.end - w.begin;
    }
    for (CompiledBlock& b : g_->blocks) {
      for (std::size_t o = 0; o < b.out_width.size(); ++o) {
        const int from_input = b.block ? b.decl.outputs()[o].width_of_input : -1;
        if (b.out_width[o] >= 0 || from_input < 0 || b.in_width[from_input] <= 0) continue;
        // A wired input passes its layout on only once its wire is resolved.
        if (b.in_writer[from_input] >= 0 && !input_resolved(b, from_input)) continue;
        b.out_width[o] = b.in_width[from_input];
        b.out_layout[o] = b.in_layout[from_input];
        changed = true;
      }
    }
  }
  for (std::size_t i = 0; i < wires_.size(); ++i) {
    Wire& w = wires_[i];
    if (slice_reported[i] || !w.resolved) continue;
    const CompiledBlock& dst = g_->blocks[w.to_block];
    const int carried = w.end - w.begin;
    if (dst.in_width[w.to_port] != carried) {
      sink_.error(w.spec->to.loc, "width mismatch: '" + w.spec->from.str() + "' carries " + std::to_string(carried) +
                                      (carried == 1 ? " element" : " elements") + " but input '" + w.spec->to.str() +
                                      "' of " + dst.type->name + " takes " + std::to_string(dst.in_width[w.to_port]));
    }
  }
  for (std::size_t b = 0; b < g_->blocks.size(); ++b) {
    const CompiledBlock& cb = g_->blocks[b];
    if (failed_[b]) continue;
    for (const auto& group : cb.decl.same_width_groups()) {
      const InputPort first = group.front();
      for (const InputPort p : group) {
        if (cb.in_width[p.index] > 0 && cb.in_width[first.index] > 0 && cb.in_width[p.index] != cb.in_width[first.index])
          sink_.error(cb.loc, "inputs '" + cb.decl.inputs()[first.index].name + "' (" + std::to_string(cb.in_width[first.index]) +
                                  " wide) and '" + cb.decl.inputs()[p.index].name + "' (" + std::to_string(cb.in_width[p.index]) +
                                  " wide) of block '" + cb.name + "' (" + cb.type->name + ") must have the same width");
      }
    }
    for (std::size_t i = 0; i < cb.in_width.size(); ++i) {
      if (cb.in_width[i] < 0 && cb.in_writer[i] >= 0)
        sink_.error(cb.loc, "cannot infer the width of input '" + cb.name + "." + cb.decl.inputs()[i].name +
                                "': it is wired in a loop of blocks whose widths follow their inputs");
    }
  }
}

void Compiler::check_inputs() {
  for (std::size_t b = 0; b < g_->blocks.size(); ++b) {
    const CompiledBlock& cb = g_->blocks[b];
    if (failed_[b]) continue;
    for (std::size_t i = 0; i < cb.decl.inputs().size(); ++i) {
      const InputDecl& in = cb.decl.inputs()[i];
      if (cb.in_writer[i] >= 0) continue;
      if (!in.optional) {
        sink_.error(cb.loc, "input '" + cb.name + "." + in.name + "' (" + cb.type->name + ", " +
                                (in.width > 0 ? std::to_string(in.width) + " wide" : std::string("of any width")) +
                                (in.doc.empty() ? "" : ": " + in.doc) + ") is not connected");
      } else if (in.width < 0) {
        for (const OutputDecl& o : cb.decl.outputs())
          if (o.width_of_input == static_cast<int>(i))
            sink_.error(cb.loc, "output '" + cb.name + "." + o.name + "' takes its width from the optional input '" +
                                    cb.name + "." + in.name + "', which is not connected; connect it");
      }
    }
  }
}

}  // namespace trellis::compiling
