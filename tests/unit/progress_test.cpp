// The progress line's text (app/progress.hpp): the time left extrapolated from the progress so
// far, or, for a stage whose end cannot be foreseen (the compression), the time elapsed and no
// target at all.
#include "wetgran/app/progress.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace wetgran {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Progress, DurationsAreMinutesAndSecondsOrHours) {
  EXPECT_EQ(format_duration(0.0), "0:00");
  EXPECT_EQ(format_duration(61.4), "1:01");
  EXPECT_EQ(format_duration(3725.0), "1:02:05");
  EXPECT_EQ(format_duration(NAN), "--:--");
  EXPECT_EQ(format_duration(-1.0), "--:--");
}

TEST(Progress, TimeLeftIsExtrapolatedFromTheRateSoFar) {
  // From strain 1 to 3 in 100 s, toward 7: 4 more strain units at 2 per 100 s.
  const std::string text = progress_text("strain", 3.0, 7.0, 1.0, 100.0, 5000, 2e7, "", EndEstimate::linear);
  EXPECT_TRUE(contains(text, "strain 3.000/7.000")) << text;
  EXPECT_TRUE(contains(text, "50 steps/s")) << text;
  EXPECT_TRUE(contains(text, "2e+05 particle-steps/s")) << text;
  EXPECT_TRUE(contains(text, "left 3:20")) << text;
  // No progress yet: no estimate.
  EXPECT_TRUE(contains(progress_text("strain", 1.0, 7.0, 1.0, 5.0, 10, 1e4, "", EndEstimate::linear), "left --:--"));
}

TEST(Progress, AStageWithoutAForeseeableEndShowsTheTimeElapsed) {
  // A compression near jamming: its solid fraction says nothing of the time still needed.
  const std::string text = progress_text("packing: phi", 0.634, 0.0, 0.3, 125.0, 250000, 1e9,
                                         "p/P 0.9992", EndEstimate::unknown);
  EXPECT_TRUE(contains(text, "packing: phi 0.634 ")) << text;
  EXPECT_FALSE(contains(text, "0.634/")) << "no target: " << text;
  EXPECT_FALSE(contains(text, "left")) << text;
  EXPECT_TRUE(contains(text, "elapsed 2:05")) << text;
  EXPECT_TRUE(contains(text, "p/P 0.9992")) << text;
}

}  // namespace
}  // namespace wetgran
