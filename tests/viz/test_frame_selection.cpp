// --viz-frames: frames, ranges, open ranges and steps select exactly the frames they name; anything else
// is refused with a message naming the part.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "kazeslam/viz/frame_selection.hpp"
#include "support/exception_message.hpp"

namespace kazeslam::viz {
namespace {

std::vector<std::size_t> selected(const FrameSelection& selection, std::size_t frames) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < frames; ++i) {
    if (selection.contains(i)) out.push_back(i);
  }
  return out;
}

TEST(FrameSelection, NamesExactlyItsFrames) {
  EXPECT_EQ(selected(FrameSelection(), 4), (std::vector<std::size_t>{0, 1, 2, 3}));
  EXPECT_EQ(selected(FrameSelection::parse("3"), 10), (std::vector<std::size_t>{3}));
  EXPECT_EQ(selected(FrameSelection::parse("2-4,8"), 10), (std::vector<std::size_t>{2, 3, 4, 8}));
  EXPECT_EQ(selected(FrameSelection::parse("7-"), 10), (std::vector<std::size_t>{7, 8, 9}));
  EXPECT_EQ(selected(FrameSelection::parse("0-/4"), 10), (std::vector<std::size_t>{0, 4, 8}));
  EXPECT_EQ(selected(FrameSelection::parse("1-8/3,9"), 12), (std::vector<std::size_t>{1, 4, 7, 9}));
}

TEST(FrameSelection, RefusesMalformedPartsNamingThem) {
  for (const char* spec : {"", "a", "3,", ",3", "5-2", "1-4/0", "4/2", "1-4/x", "-3", "1--4", "2 "}) {
    const std::string message = test::message_of<std::invalid_argument>([&] { FrameSelection::parse(spec); });
    EXPECT_NE(message.find("frame selection '" + std::string(spec) + "'"), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace kazeslam::viz
