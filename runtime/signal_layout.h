#pragma once
// The named structure of a port's elements, declared by a block (docs/writing-blocks.md, "Structured ports"):
// named header fields first, then records of named fields, one name per record.
//
//   a pose            header {x, y, psi}                                   3 elements
//   an obstacle list  records {x, y, vx, vy, r_safe} named Obs1, Moving1   5 per record
//   the NMPC window   header {T_s}, records {x_d, y_d, psi_d, u_d, r_d}    1 + 5 per stage
//
// A port without a layout is a plain vector (most ports). Inputs declare the header and the record fields they
// expect; their record count is inherited from the wire. Load-time code: allocates.

#include <optional>
#include <string>
#include <vector>

namespace trellis {

struct SignalLayout {
  std::vector<std::string> header;   // named elements before the records
  std::vector<std::string> fields;   // the fields of each record (empty: no records)
  std::vector<std::string> records;  // the records' names, in order (inputs: empty, the count is inherited)

  // A record of named fields, without repetition (a pose [x, y, psi]).
  static SignalLayout named(std::vector<std::string> fields);
  // Records of `fields`, one per name in `names` (an input passes no names: the count comes from the wire).
  static SignalLayout records_of(std::vector<std::string> fields, std::vector<std::string> names = {});
  // The same layout with named elements before the records.
  SignalLayout with_header(std::vector<std::string> names) const;

  bool structured() const { return !header.empty() || !fields.empty(); }
  int width() const { return static_cast<int>(header.size() + fields.size() * records.size()); }
  // Whether a port this wide has this header and a whole number of these records.
  bool fits(int width) const;
  // The same header and record fields (record names and counts may differ).
  bool same_shape(const SignalLayout& other) const;
  // "{x, y, vx, vy, r_safe} x 5 (Obs1, Obs2, ...)", "{x, y, psi}", "unstructured".
  std::string str() const;
};

// What a selection of a port picks: elements [begin, end) of the port, and their layout (unstructured when the
// selection cuts through a record).
struct SignalSelection {
  int begin = 0, end = 0;
  SignalLayout layout;
};

// Elements [begin, end) of a port of this layout: header fields inside it keep their names, whole records keep
// their structure; anything else is unstructured.
SignalLayout slice_layout(const SignalLayout& layout, int begin, int end);

// Selects within a port of `layout` and `width`: first the element slice [begin, end) (end -1: to the end), then
// the record named `record` (if any), then the field named `field` (of that record, or of the header). On failure
// returns nothing and says why, naming what there is ("its records: Obs1, Moving1").
std::optional<SignalSelection> select_in(const SignalLayout& layout, int width, int begin, int end,
                                         const std::string& record, const std::string& field, std::string& why);

}  // namespace trellis
