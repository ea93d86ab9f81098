#include "runtime/dot_writer.h"

#include <map>
#include <set>

namespace trellis {
namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Text inside a record label: the record's field characters and the quoted string's own (" and the backslash)
// are escaped once, so the label is written between quotes as it is (quoted() would escape its \n line breaks).
std::string record_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '{' || c == '}' || c == '|' || c == '<' || c == '>' || c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

struct Cluster {
  std::vector<int> blocks;
  std::map<std::string, Cluster> children;
};

void emit_cluster(const CompiledGraph& g, const std::string& path, const Cluster& c, int depth, std::string& out) {
  const std::string indent(2 * depth, ' ');
  for (const auto& [name, child] : c.children) {
    const std::string child_path = path.empty() ? name : path + "/" + name;
    out += indent + "subgraph " + quoted("cluster_" + child_path) + " {\n";
    out += indent + "  label=" + quoted(name) + "; style=rounded; color=gray50;\n";
    emit_cluster(g, child_path, child, depth + 1, out);
    out += indent + "}\n";
  }
  for (int b : c.blocks) {
    const CompiledBlock& cb = g.blocks[b];
    std::string inputs, outputs;
    for (std::size_t i = 0; i < cb.decl.inputs().size(); ++i)
      inputs += (i ? "|" : "") + std::string("<i") + std::to_string(i) + "> " + record_text(cb.decl.inputs()[i].name);
    for (std::size_t o = 0; o < cb.decl.outputs().size(); ++o)
      outputs += (o ? "|" : "") + std::string("<o") + std::to_string(o) + "> " + record_text(cb.decl.outputs()[o].name);
    const auto slash = cb.name.rfind('/');
    const std::string short_name = slash == std::string::npos ? cb.name : cb.name.substr(slash + 1);
    std::string label = "{";
    if (!inputs.empty()) label += "{" + inputs + "}|";
    label += record_text(short_name) + "\\n" + record_text(cb.type->name) + "\\n" + record_text(cb.sample_time.str());
    if (!outputs.empty()) label += "|{" + outputs + "}";
    label += "}";
    out += indent + quoted(cb.name) + " [label=\"" + label + "\"];\n";
  }
}

}  // namespace

std::string graph_to_dot(const CompiledGraph& g) {
  Cluster root;
  for (std::size_t b = 0; b < g.blocks.size(); ++b) {
    Cluster* c = &root;
    const std::string& name = g.blocks[b].name;
    std::size_t start = 0;
    for (std::size_t slash = name.find('/'); slash != std::string::npos; slash = name.find('/', start)) {
      c = &c->children[name.substr(start, slash - start)];
      start = slash + 1;
    }
    c->blocks.push_back(static_cast<int>(b));
  }
  std::string out = "digraph " + quoted(g.name) + " {\n";
  out += "  rankdir=LR;\n  node [shape=record, fontname=\"Helvetica\", fontsize=10];\n";
  out += "  edge [fontname=\"Helvetica\", fontsize=9];\n";
  emit_cluster(g, "", root, 1, out);
  for (std::size_t b = 0; b < g.blocks.size(); ++b) {
    const CompiledBlock& cb = g.blocks[b];
    for (std::size_t i = 0; i < cb.in_writer.size(); ++i) {
      const int w = cb.in_writer[i];
      if (w < 0) continue;
      const CompiledBlock& src = g.blocks[w];
      // The writing port is the one whose buffer range contains this input's offset.
      std::size_t port = 0;
      for (std::size_t o = 0; o < src.out_offset.size(); ++o)
        if (cb.in_offset[i] >= src.out_offset[o] && cb.in_offset[i] < src.out_offset[o] + src.out_width[o]) port = o;
      const bool feedthrough = cb.decl.inputs()[i].feedthrough == Feedthrough::Direct;
      out += "  " + quoted(src.name) + ":o" + std::to_string(port) + " -> " + quoted(cb.name) + ":i" + std::to_string(i) +
             " [label=" + quoted(std::to_string(cb.in_width[i])) + (feedthrough ? "" : ", style=dashed") + "];\n";
    }
  }
  return out + "}\n";
}

}  // namespace trellis
