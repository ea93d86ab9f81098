// Compiler stage: port widths and layouts. Inherited widths (and the layouts that go with them) follow the wires,
// each wire and output settled once (a worklist, linear in the graph's size); a wire's selection by name is resolved once its source's layout is known. Then every
// wire's width is checked against its input, structured inputs against the layout they are wired to, and
// unconnected inputs are reported (optional ones read zeros).

#include <deque>

#include "runtime/graph_compiler.h"

namespace trellis::compiling {

// Resolves the wire's selection in its source port once the source's width and layout are known. False (and
// reported) when the selection is not in the port.
bool Compiler::resolve_wire(Wire& w) {
  const CompiledBlock& src = g_->blocks[w.from_block];
  const PortRef& from = w.spec->from;
  std::string why;
  if (!valid_slice(w.begin, w.end)) {
    sink_.error(from.loc, "element selection '" + from.str() + "' starts outside any port");
    return false;
  }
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

// A failed block's consequences, followed downstream: an output whose width follows an input fed by a failed
// block has no width either, so the inputs it is wired to count as fed by the failure too (a fixed point; each
// input is marked once).
void Compiler::failure_follows_wires() {
  bool changed = true;
  while (changed) {
    changed = false;
    for (const Wire& w : wires_) {
      if (fed_by_failed_[w.to_block][w.to_port] || w.resolved) continue;
      const CompiledBlock& src = g_->blocks[w.from_block];
      const int from_input = src.decl.outputs()[w.from_port].width_of_input;
      if (from_input >= 0 && fed_by_failed_[w.from_block][from_input]) {
        fed_by_failed_[w.to_block][w.to_port] = true;
        changed = true;
      }
    }
  }
}

void Compiler::resolve_widths() {
  // An optional input of inherited width that nothing drives is absent: 0 wide (check_inputs() reports an output
  // that would take its width from it).
  for (CompiledBlock& b : g_->blocks) {
    for (std::size_t i = 0; i < b.in_width.size(); ++i)
      if (b.in_writer[i] < 0 && b.in_width[i] < 0 && b.decl.inputs()[i].optional) b.in_width[i] = 0;
  }
  // A worklist, so that each wire and each output is settled once: a wire is resolved when its source's width is
  // known, and an output of its input's width follows once that input's wire is resolved.
  const std::size_t n = g_->blocks.size();
  std::vector<std::vector<int>> wires_from(n);  // by source block
  std::vector<std::vector<int>> wire_into(n);   // by destination block and input: the wire, or -1
  for (std::size_t b = 0; b < n; ++b) wire_into[b].assign(g_->blocks[b].in_width.size(), -1);
  for (std::size_t i = 0; i < wires_.size(); ++i) {
    wires_from[wires_[i].from_block].push_back(static_cast<int>(i));
    wire_into[wires_[i].to_block][wires_[i].to_port] = static_cast<int>(i);
  }
  std::vector<bool> slice_reported(wires_.size(), false);
  std::deque<int> ready;  // wires whose source width is known
  auto pass_widths_on = [&](int block) {
    CompiledBlock& b = g_->blocks[block];
    for (std::size_t o = 0; o < b.out_width.size(); ++o) {
      const int from_input = b.block ? b.decl.outputs()[o].width_of_input : -1;
      if (b.out_width[o] >= 0 || from_input < 0 || b.in_width[from_input] <= 0) continue;
      // A wired input passes its layout on only once its wire is resolved.
      const int wire = wire_into[block][from_input];
      if (wire >= 0 && !wires_[wire].resolved) continue;
      b.out_width[o] = b.in_width[from_input];
      b.out_layout[o] = b.in_layout[from_input];
      for (int i : wires_from[block])
        if (wires_[i].from_port == static_cast<int>(o)) ready.push_back(i);
    }
  };
  for (std::size_t i = 0; i < wires_.size(); ++i)
    if (g_->blocks[wires_[i].from_block].out_width[wires_[i].from_port] >= 0) ready.push_back(static_cast<int>(i));
  for (std::size_t b = 0; b < n; ++b) pass_widths_on(static_cast<int>(b));
  while (!ready.empty()) {
    const int i = ready.front();
    ready.pop_front();
    Wire& w = wires_[i];
    if (slice_reported[i] || w.resolved) continue;
    if (!resolve_wire(w)) {
      slice_reported[i] = true;
      failed_[w.to_block] = true;  // its width cannot be known: say nothing more about it
      continue;
    }
    int& dst = g_->blocks[w.to_block].in_width[w.to_port];
    if (dst < 0) dst = w.end - w.begin;
    pass_widths_on(w.to_block);
  }
  failure_follows_wires();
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
      if (cb.in_width[i] < 0 && cb.in_writer[i] >= 0 && !fed_by_failed_[b][i])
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
      if (cb.in_writer[i] >= 0 || fed_by_failed_[b][i]) continue;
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
