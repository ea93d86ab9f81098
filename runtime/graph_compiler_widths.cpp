// Compiler stage: port widths. Inherited widths follow the wires until nothing changes; then every wire's width is
// checked against its input, and unconnected inputs are reported (optional ones read zeros).

#include "runtime/graph_compiler.h"

namespace trellis::compiling {

void Compiler::resolve_widths() {
  // An optional input of inherited width that nothing drives is absent: 0 wide (check_inputs() reports an output
  // that would take its width from it).
  for (CompiledBlock& b : g_->blocks) {
    for (std::size_t i = 0; i < b.in_width.size(); ++i)
      if (b.in_writer[i] < 0 && b.in_width[i] < 0 && b.decl.inputs()[i].optional) b.in_width[i] = 0;
  }
  std::vector<bool> slice_reported(wires_.size(), false);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t i = 0; i < wires_.size(); ++i) {
      Wire& w = wires_[i];
      const int source_width = g_->blocks[w.from_block].out_width[w.from_port];
      if (source_width < 0 || slice_reported[i]) continue;
      const int end = w.end < 0 ? source_width : w.end;
      if (w.begin >= source_width || end > source_width) {
        sink_.error(w.spec->from.loc, "element selection '" + w.spec->from.str() + "' is outside the port, which has " +
                                          std::to_string(source_width) + " elements");
        slice_reported[i] = true;
        failed_[w.to_block] = true;  // its width cannot be known: say nothing more about it
        continue;
      }
      int& dst = g_->blocks[w.to_block].in_width[w.to_port];
      if (dst < 0) {
        dst = end - w.begin;
        changed = true;
      }
    }
    for (CompiledBlock& b : g_->blocks) {
      for (std::size_t o = 0; o < b.out_width.size(); ++o) {
        const int from_input = b.block ? b.decl.outputs()[o].width_of_input : -1;
        if (b.out_width[o] < 0 && from_input >= 0 && b.in_width[from_input] > 0) {
          b.out_width[o] = b.in_width[from_input];
          changed = true;
        }
      }
    }
  }
  for (std::size_t i = 0; i < wires_.size(); ++i) {
    Wire& w = wires_[i];
    const int source_width = g_->blocks[w.from_block].out_width[w.from_port];
    if (slice_reported[i] || source_width < 0) continue;
    if (w.end < 0) w.end = source_width;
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
