#include "runtime/signal_layout.h"

#include <algorithm>

namespace trellis {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

int index_in(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

}  // namespace

SignalLayout SignalLayout::named(std::vector<std::string> fields) {
  SignalLayout l;
  l.header = std::move(fields);
  return l;
}

SignalLayout SignalLayout::records_of(std::vector<std::string> fields, std::vector<std::string> names) {
  SignalLayout l;
  l.fields = std::move(fields);
  l.records = std::move(names);
  return l;
}

SignalLayout SignalLayout::with_header(std::vector<std::string> names) const {
  SignalLayout l = *this;
  l.header = std::move(names);
  return l;
}

bool SignalLayout::fits(int w) const {
  const int rest = w - static_cast<int>(header.size());
  if (fields.empty()) return rest == 0;
  return rest >= 0 && rest % static_cast<int>(fields.size()) == 0;
}

bool SignalLayout::same_shape(const SignalLayout& other) const {
  return header == other.header && fields == other.fields;
}

std::string SignalLayout::str() const {
  if (!structured()) return "unstructured";
  std::string s;
  if (!header.empty()) s = "{" + joined(header) + "}";
  if (!fields.empty()) {
    s += (s.empty() ? "" : " then ") + std::string("records {") + joined(fields) + "}";
    if (!records.empty()) {
      std::vector<std::string> shown(records.begin(), records.begin() + std::min<std::size_t>(records.size(), 6));
      s += " x " + std::to_string(records.size()) + " (" + joined(shown) + (records.size() > shown.size() ? ", ..." : "") + ")";
    }
  }
  return s;
}

SignalLayout slice_layout(const SignalLayout& layout, int begin, int end) {
  if (!layout.structured()) return {};
  if (begin == 0 && end == layout.width()) return layout;
  const int h = static_cast<int>(layout.header.size());
  const int f = static_cast<int>(layout.fields.size());
  SignalLayout out;
  for (int i = begin; i < std::min(end, h); ++i) out.header.push_back(layout.header[static_cast<std::size_t>(i)]);
  if (end > h) {
    const int first = std::max(begin, h) - h;
    const int last = end - h;
    if (f == 0 || first % f != 0 || last % f != 0) return {};  // cuts through a record
    out.fields = layout.fields;
    out.records.assign(layout.records.begin() + first / f, layout.records.begin() + last / f);
  }
  return out;
}

std::optional<SignalSelection> select_in(const SignalLayout& layout, int width, int begin, int end,
                                         const std::string& record, const std::string& field, std::string& why) {
  if (end < 0) end = width;
  if (begin >= width || end > width) {
    why = "is outside the port, which has " + std::to_string(width) + " elements";
    return std::nullopt;
  }
  SignalSelection s{begin, end, slice_layout(layout, begin, end)};
  if (record.empty() && field.empty()) return s;
  if (!s.layout.structured()) {
    why = "names a part of an unstructured signal (" + std::to_string(end - begin) +
          " plain elements); select elements by index, [i] or [begin:end]";
    return std::nullopt;
  }
  const int h = static_cast<int>(s.layout.header.size());
  const int f = static_cast<int>(s.layout.fields.size());
  if (!record.empty()) {
    const int r = index_in(s.layout.records, record);
    if (r < 0) {
      why = s.layout.records.empty() ? "names record '" + record + "', but the signal has no records"
                                     : "has no record '" + record + "'; its records: " + joined(s.layout.records);
      return std::nullopt;
    }
    s.begin += h + r * f;
    s.end = s.begin + f;
    s.layout = SignalLayout::records_of(s.layout.fields, {record});
    if (field.empty()) return s;
    const int i = index_in(s.layout.fields, field);
    if (i < 0) {
      why = "has no field '" + field + "' in record '" + record + "'; its fields: " + joined(s.layout.fields);
      return std::nullopt;
    }
    s.begin += i;
    s.end = s.begin + 1;
    s.layout = {};
    return s;
  }
  const int i = index_in(s.layout.header, field);
  if (i < 0) {
    std::string there = s.layout.header.empty() ? "it has no header fields" : "its fields: " + joined(s.layout.header);
    if (!s.layout.records.empty()) there += "; its records (select one first, [name]." + field + "): " + joined(s.layout.records);
    why = "has no field '" + field + "'; " + there;
    return std::nullopt;
  }
  s.begin += i;
  s.end = s.begin + 1;
  s.layout = {};
  return s;
}

}  // namespace trellis
