#include "airhunt/core/text.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace airhunt {
namespace {

TEST(Utf8Test, ValidTextPasses) {
  EXPECT_FALSE(FindInvalidUtf8("").has_value());
  EXPECT_FALSE(FindInvalidUtf8("the red car").has_value());
  EXPECT_FALSE(FindInvalidUtf8("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x9A\x81").has_value());  // é € 🚁
  EXPECT_EQ(Utf8Error("plain"), "");
  EXPECT_EQ(RepairUtf8("caf\xC3\xA9"), "caf\xC3\xA9");
}

TEST(Utf8Test, InvalidSequencesAreFound) {
  EXPECT_EQ(FindInvalidUtf8("car \xff"), 4u);
  EXPECT_EQ(FindInvalidUtf8("\xC0\xAF"), 0u);            // overlong '/'
  EXPECT_EQ(FindInvalidUtf8("a\xED\xA0\x80"), 1u);       // surrogate U+D800
  EXPECT_EQ(FindInvalidUtf8("\xF4\x90\x80\x80"), 0u);    // past U+10FFFF
  EXPECT_EQ(FindInvalidUtf8("ab\xE2\x82"), 2u);          // cut short
  EXPECT_EQ(FindInvalidUtf8("\x80"), 0u);                // lone continuation byte
  EXPECT_EQ(Utf8Error("line one\nline \xfe two"), "invalid UTF-8 at byte 14 (line 2)");
}

TEST(Utf8Test, RepairReplacesEachMaximalInvalidPartWithOneReplacementCharacter) {
  const std::string fffd = "\xEF\xBF\xBD";
  EXPECT_EQ(RepairUtf8("car \xff"), "car " + fffd);
  EXPECT_EQ(RepairUtf8("ab\xE2\x82"), "ab" + fffd);           // a cut sequence is one part
  EXPECT_EQ(RepairUtf8("\xE2\x82x"), fffd + "x");
  EXPECT_EQ(RepairUtf8("\xff\xfe"), fffd + fffd);
  EXPECT_FALSE(FindInvalidUtf8(RepairUtf8("\xC0\xAF\xED\xA0\x80\xF4\x90\x80\x80 ok")).has_value());
}

}  // namespace
}  // namespace airhunt
