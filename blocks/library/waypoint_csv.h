// Waypoint files (the reference trajectory's, a mission's): one "x,y" per line [m], world frame. In the library
// because the controller (reference.waypoints) and the monitors (monitor.mission_progress) both read them.
//
// Format: fields separated by a comma (spaces and tabs around them ignored); '#' starts a comment that runs to
// the end of the line; blank lines are skipped; the first non-blank line may be a header (any line whose two
// fields are not both numbers, e.g. "x,y"). Every error is reported as "file:line: what was found, expected".
#pragma once

#include <istream>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/library/types.h"

namespace trellis::laws {

class WaypointFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads waypoints from `in`; `source` names the input in error messages. Requires at least 2 waypoints and
// rejects a waypoint equal to the previous one. Throws WaypointFileError.
std::vector<Waypoint> parse_waypoints_csv(std::istream& in, const std::string& source);

// Opens and reads `path`. Throws WaypointFileError (also when the file cannot be opened).
std::vector<Waypoint> read_waypoints_csv(const std::string& path);

}  // namespace trellis::laws
