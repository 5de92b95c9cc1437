// The text helpers (lnss/core/text.hpp). Oracle: the C library in the "C" locale (the
// program never sets another): isBlank agrees with std::isspace, and lower/upper/iequals with
// std::tolower/std::toupper, for every one of the 256 byte values.
#include <gtest/gtest.h>

#include <cctype>
#include <string>
#include <vector>

#include "lnss/core/text.hpp"

using namespace lnss;

TEST(Text, BlanksAreTheCLocaleSpaces) {
  for (int i = 0; i < 256; ++i) {
    const char c = static_cast<char>(i);
    EXPECT_EQ(text::isBlank(c), std::isspace(i) != 0) << "byte " << i;
    EXPECT_EQ(text::lower(std::string(1, c)), std::string(1, static_cast<char>(std::tolower(i)))) << "byte " << i;
    EXPECT_EQ(text::upper(std::string(1, c)), std::string(1, static_cast<char>(std::toupper(i)))) << "byte " << i;
  }
}

TEST(Text, TrimCutsBlanksAtBothEndsOnlyAndStaysInsideItsInput) {
  constexpr std::string_view s = " \t\r\n\v\f IIR-M  x\t\r\n";
  static_assert(text::trim(s) == "IIR-M  x");
  static_assert(text::trimRight(s) == " \t\r\n\v\f IIR-M  x");
  static_assert(text::trimLeft(s) == "IIR-M  x\t\r\n");
  EXPECT_EQ(text::trim(s).data(), s.data() + 7);
  const std::string_view blank = " \t \r";
  EXPECT_TRUE(text::trim(blank).empty());
  EXPECT_EQ(text::trim(blank).data(), blank.data());  // an empty view at the start
  EXPECT_EQ(text::trim(""), "");
}

TEST(Text, CaseHelpersTouchOnlyAsciiLetters) {
  EXPECT_EQ(text::lower(".OBJ"), ".obj");
  EXPECT_EQ(text::upper("gcrf_2000"), "GCRF_2000");
  EXPECT_EQ(text::lower("\xC3\x89T\xC3\x89"), "\xC3\x89t\xC3\x89");  // UTF-8 bytes unchanged
  static_assert(text::iequals("PRS-10", "prs-10"));
  static_assert(!text::iequals("CSAC", "CSA"));
  static_assert(!text::iequals("MAC", "MAD"));
}

TEST(Text, WordsSplitAtRunsOfBlanks) {
  const std::string_view s = "\tG13  24876U 97035A\r\n";
  const std::vector<std::string_view> w = text::words(s);
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0], "G13");
  EXPECT_EQ(w[1], "24876U");
  EXPECT_EQ(w[2], "97035A");
  EXPECT_EQ(w[1].data(), s.data() + 6);  // views into the input
  EXPECT_TRUE(text::words(" \t\r\n").empty());
  EXPECT_TRUE(text::words("").empty());
}
