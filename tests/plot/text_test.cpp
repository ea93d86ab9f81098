// Labels: malformed UTF-8 is repaired before it reaches Cairo, and text measures as DejaVu Sans does.

#include "io/plot/text.h"

#include <gtest/gtest.h>

#include "io/plot/cairo_handles.h"
#include "io/plot/figure.h"

namespace trellis::plot {
namespace {

TEST(PlotText, ValidUtf8PassesThroughUnchanged) {
  for (const std::string text : {"", "u_λ", "e^(−V_h)", "x [m]", "\xF0\x9F\x98\x80"}) EXPECT_EQ(valid_utf8(text), text);
}

TEST(PlotText, MalformedBytesBecomeReplacementCharacters) {
  const std::string replacement = "\xEF\xBF\xBD";
  EXPECT_EQ(valid_utf8("a\xFF" "b"), "a" + replacement + "b");
  EXPECT_EQ(valid_utf8("\xCE"), replacement);                 // truncated λ
  EXPECT_EQ(valid_utf8("\x80x"), replacement + "x");          // stray continuation byte
  EXPECT_EQ(valid_utf8("\xC0\xAF"), replacement + replacement);  // overlong '/'
  EXPECT_EQ(valid_utf8("\xED\xA0\x80"), replacement + replacement + replacement);  // a UTF-16 surrogate
}

class PlotTextMetrics : public ::testing::Test {
 protected:
  SurfaceHandle surface{cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1)};
  ContextHandle cr{cairo_create(surface.get())};
  Text text{cr.get(), kDefaultFontFamily};
};

TEST_F(PlotTextMetrics, LineBoxAndAdvanceScaleWithTheSize) {
  // DejaVu Sans: ascent 0.928 em, descent 0.236 em; "0" advances 0.636 em.
  EXPECT_NEAR(text.ascent(100), 93, 2);
  EXPECT_NEAR(text.descent(100), 24, 2);
  EXPECT_NEAR(text.advance("0", 100), 64, 2);
  EXPECT_NEAR(text.advance("0000", 100), 4 * 63.6, 3);
  EXPECT_EQ(text.advance("", 13), 0);
}

TEST_F(PlotTextMetrics, BrokenLabelsStillMeasureAndLeaveTheContextUsable) {
  EXPECT_GT(text.advance("bad \xFF label", 13), text.advance("bad  label", 13));
  EXPECT_EQ(cairo_status(cr.get()), CAIRO_STATUS_SUCCESS);
}

}  // namespace
}  // namespace trellis::plot
