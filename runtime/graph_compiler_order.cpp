// Compiler stage: the execution order. Blocks are sorted by their direct-feedthrough wires; a cycle of them is an
// algebraic loop, reported with the blocks in the cycle (Tarjan's strongly connected components).

#include <algorithm>
#include <map>
#include <queue>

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

  // Tarjan's strongly connected components, with an explicit stack of (block, next edge to follow) so that a chain
  // of any length needs no call stack: every component with a cycle is an algebraic loop.
  std::vector<int> index(n, -1), low(n, 0), stack;
  std::vector<bool> on_stack(n, false);
  int counter = 0;
  std::vector<std::vector<int>> loops;
  std::vector<std::pair<int, std::size_t>> calls;
  for (int root = 0; root < n; ++root) {
    if (index[root] >= 0) continue;
    calls.push_back({root, 0});
    while (!calls.empty()) {
      auto& [v, edge] = calls.back();
      if (edge == 0) {
        index[v] = low[v] = counter++;
        stack.push_back(v);
        on_stack[v] = true;
      }
      if (edge < next[v].size()) {
        const int w = next[v][edge++];
        if (index[w] < 0) calls.push_back({w, 0});  // `v` and `edge` are not used after this
        else if (on_stack[w]) low[v] = std::min(low[v], index[w]);
        continue;
      }
      const int done = v;
      calls.pop_back();
      if (!calls.empty()) low[calls.back().first] = std::min(low[calls.back().first], low[done]);
      if (low[done] != index[done]) continue;
      std::vector<int> component;
      int w = -1;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack[w] = false;
        component.push_back(w);
      } while (w != done);
      const bool self_loop = std::find(next[done].begin(), next[done].end(), done) != next[done].end();
      if (component.size() > 1 || self_loop) loops.push_back(component);
    }
  }

  for (auto& component : loops) {
    // One cycle inside the component, from its first-declared block back to it, for a readable message: a
    // breadth-first search within the component (iterative, and the shortest such cycle).
    std::sort(component.begin(), component.end());
    const int first = component.front();
    std::map<int, int> came_from;  // block -> the block before it on the search
    std::queue<int> frontier;
    frontier.push(first);
    int last = -1;  // the block whose edge closes the cycle
    while (!frontier.empty() && last < 0) {
      const int v = frontier.front();
      frontier.pop();
      for (int w : next[v]) {
        if (!std::binary_search(component.begin(), component.end(), w)) continue;
        if (w == first) {
          last = v;
          break;
        }
        if (came_from.emplace(w, v).second) frontier.push(w);
      }
    }
    std::vector<int> path;
    for (int v = last; v != first; v = came_from.at(v)) path.push_back(v);
    path.push_back(first);
    std::reverse(path.begin(), path.end());
    std::string cycle;
    for (int v : path) cycle += g_->blocks[v].name + " -> ";
    cycle += g_->blocks[first].name;
    sink_.error(g_->blocks[first].loc,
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
