// Tests render/text.cpp: text is drawn inside its measured box, in the given colour and scale.
#include "render/text.h"

#include <gtest/gtest.h>

namespace vibrobed::render {
namespace {

TEST(Text, DrawsInsideItsBox) {
  Canvas c(200, 60, {255, 255, 255});
  const int w = drawText(c, 10, 10, "Gamma 11", {0, 0, 0}, 2);
  EXPECT_EQ(w, textWidth("Gamma 11", 2));
  EXPECT_GT(w, 40);
  int inked = 0, outside = 0;
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x) {
      const bool ink = c.image().pixels[3 * (size_t(y) * c.width() + x)] == 0;
      inked += ink;
      outside += ink && (x < 10 || x >= 10 + w || y < 10 || y >= 10 + 2 * kTextHeight + 2);
    }
  EXPECT_GT(inked, 50);
  EXPECT_EQ(outside, 0);
}

}  // namespace
}  // namespace vibrobed::render
