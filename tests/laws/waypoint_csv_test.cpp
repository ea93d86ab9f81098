// Waypoint CSV reader.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "blocks/library/waypoint_csv.h"

namespace trellis::laws {
namespace {

std::string error_of(const std::string& text) {
  std::istringstream in(text);
  try {
    parse_waypoints_csv(in, "route.csv");
  } catch (const WaypointFileError& e) {
    return e.what();
  }
  return "";
}

TEST(WaypointCsvLaw, ParsesHeaderCommentsAndBlankLines) {
  std::istringstream in("# orchard route\r\nx, y\r\n\r\n0,0\n 1.5 , -2e-1  # first row\n+3,4\n\n");
  const std::vector<Waypoint> wp = parse_waypoints_csv(in, "route.csv");
  ASSERT_EQ(wp.size(), 3u);
  EXPECT_EQ(wp[1].x, 1.5);
  EXPECT_EQ(wp[1].y, -0.2);
  EXPECT_EQ(wp[2].x, 3.0);
}

TEST(WaypointCsvLaw, ErrorsNameFileAndLine) {
  EXPECT_EQ(error_of("x,y\n0,0\n1,abc\n"), "route.csv:3: '1,abc' is not a pair of numbers; expected x,y in metres");
  EXPECT_EQ(error_of("0,0\n1,2,3\n"), "route.csv:2: found 3 field(s) in '1,2,3'; expected 2 comma-separated numbers x,y");
  EXPECT_EQ(error_of("0,0\n1 2\n"), "route.csv:2: found 1 field(s) in '1 2'; expected 2 comma-separated numbers x,y");
  EXPECT_EQ(error_of("0,0\n# c\n0,0\n"),
            "route.csv:3: waypoint '0,0' repeats the previous one (line 1); consecutive waypoints must differ");
  EXPECT_EQ(error_of("0,0\n1,inf\n"), "route.csv:2: waypoint '1,inf' is not finite; expected finite x,y in metres");
  EXPECT_EQ(error_of("x,y\n0,0\n"), "route.csv:2: found 1 waypoint(s); expected at least 2");
  EXPECT_EQ(error_of("x,y\nu,v\n0,0\n"), "route.csv:2: 'u,v' is not a pair of numbers; expected x,y in metres");
  EXPECT_EQ(error_of("1,foo\n0,0\n1,1\n"), "route.csv:1: '1,foo' is not a pair of numbers; expected x,y in metres");
}

TEST(WaypointCsvLaw, ReadsFileAndReportsMissingFile) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / "trellis_laws_waypoints_test.csv";
  {
    std::ofstream out(path);
    out << "x,y\n0,0\n10,0\n10,2.7\n";
  }
  const std::vector<Waypoint> wp = read_waypoints_csv(path.string());
  EXPECT_EQ(wp.size(), 3u);
  std::filesystem::remove(path);
  try {
    read_waypoints_csv(path.string());
    FAIL();
  } catch (const WaypointFileError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("cannot read the waypoint file: cannot open '" + path.string() + "'", 0), 0u)
        << e.what();
  }
  // Read through runtime/input_file.h: a device is refused by its type, never read without end.
  try {
    read_waypoints_csv("/dev/zero");
    FAIL();
  } catch (const WaypointFileError& e) {
    EXPECT_NE(std::string(e.what()).find("'/dev/zero' is a character device, not a regular file"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace trellis::laws
