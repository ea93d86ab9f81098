// Compiler stage: the execution order. Blocks are sorted by their direct-feedthrough wires; a cycle of them is an
// algebraic loop, reported with the blocks in the cycle (Tarjan's strongly connected components).

#include <algorithm>
#include <functional>
#include <queue>
#include <set>

#include "runtime/graph_compiler.h"

namespace trellis::compiling {

void Compiler::order_blocks() {
  const int n = static_cast<int>(g_->blocks.size());
  std::vector<std::vector<int>> next(n);
  std::vector<std::vector<std::string>> via(n);  // the input each edge enters, for messages
  for (const Wire& w : wires_) {
    const CompiledBlock& dst = g_->blocks[w.to_block];
    if (dst.decl.inputs()[w.to_port].feedthrough != Feedthrough::Direct) continue;
    next[w.from_block].push_back(w.to_block);
  }
  for (auto& list : next) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }

  // Tarjan's strongly connected components: every component with a cycle is an algebraic loop.
  std::vector<int> index(n, -1), low(n, 0), stack;
  std::vector<bool> on_stack(n, false);
  int counter = 0;
  std::vector<std::vector<int>> loops;
  std::function<void(int)> visit = [&](int v) {
    index[v] = low[v] = counter++;
    stack.push_back(v);
    on_stack[v] = true;
    for (int w : next[v]) {
      if (index[w] < 0) {
        visit(w);
        low[v] = std::min(low[v], low[w]);
      } else if (on_stack[w]) {
        low[v] = std::min(low[v], index[w]);
      }
    }
    if (low[v] == index[v]) {
      std::vector<int> component;
      int w = -1;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = false;
        component.push_back(w);
      } while (w != v);
      const bool self_loop = std::find(next[v].begin(), next[v].end(), v) != next[v].end();
      if (component.size() > 1 || self_loop) loops.push_back(component);
    }
  };
  for (int v = 0; v < n; ++v)
    if (index[v] < 0) visit(v);

  for (auto& component : loops) {
    // Walk one cycle inside the component, starting at its first-declared block, for a readable message.
    std::sort(component.begin(), component.end());
    const std::set<int> members(component.begin(), component.end());
    std::vector<int> path{component.front()};
    std::set<int> seen{component.front()};
    std::function<bool(int)> walk = [&](int v) {
      for (int w : next[v]) {
        if (!members.count(w)) continue;
        if (w == path.front()) return true;
        if (seen.count(w)) continue;
        seen.insert(w);
        path.push_back(w);
        if (walk(w)) return true;
        path.pop_back();
      }
      return false;
    };
    walk(component.front());
    std::string cycle;
    for (int v : path) cycle += g_->blocks[v].name + " -> ";
    cycle += g_->blocks[path.front()].name;
    sink_.error(g_->blocks[path.front()].loc,
                "algebraic loop: " + cycle + " (each block's output depends directly on its input); break it with a "
                "block without direct feedthrough, such as math.unit_delay or math.integrator");
  }
  if (!loops.empty()) return;

  // Kahn's algorithm, always taking the first-declared ready block, so the order is deterministic.
  std::vector<int> indegree(n, 0);
  for (int v = 0; v < n; ++v)
    for (int w : next[v]) ++indegree[w];
  std::priority_queue<int, std::vector<int>, std::greater<int>> ready;
  for (int v = 0; v < n; ++v)
    if (indegree[v] == 0) ready.push(v);
  while (!ready.empty()) {
    const int v = ready.top();
    ready.pop();
    g_->order.push_back(v);
    for (int w : next[v])
      if (--indegree[w] == 0) ready.push(w);
  }
}

}  // namespace trellis::compiling
