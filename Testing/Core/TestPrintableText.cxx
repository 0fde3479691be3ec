// Text from files shown on a terminal or in the viewer's list: control characters written out.
#include <gtest/gtest.h>

#include "PrintableText.h"

using segrc::PrintableText;

TEST(PrintableText, ControlCharactersAreWrittenOut)
{
  EXPECT_EQ(PrintableText("liver\x1b[2J"), "liver\\x1b[2J"); // clears no screen
  EXPECT_EQ(PrintableText("liver\nwarning: forged"), "liver\\nwarning: forged");
  EXPECT_EQ(PrintableText("a\tb\rc"), "a\\tb\\rc");
  EXPECT_EQ(PrintableText(std::string("nul\0del\x7f", 8)), "nul\\x00del\\x7f");
  EXPECT_EQ(PrintableText("csi\xc2\x9b"
                          "31m"),
            "csi\\u009b31m"); // a C1 control in UTF-8
}

TEST(PrintableText, PrintableTextAndUtf8AreKept)
{
  EXPECT_EQ(PrintableText("left kidney (L) 100%"), "left kidney (L) 100%");
  EXPECT_EQ(PrintableText("L\xc3\xa4sion \xe2\x86\x92 \xf0\x9f\xab\x80"),
            "L\xc3\xa4sion \xe2\x86\x92 \xf0\x9f\xab\x80"); // Läsion → and a 4-byte character
  EXPECT_EQ(PrintableText("back\\slash"), "back\\slash");
}

TEST(PrintableText, BytesThatAreNotUtf8AreWrittenOut)
{
  EXPECT_EQ(PrintableText("latin1 \xe4"), "latin1 \\xe4"); // a Latin-1 byte
  EXPECT_EQ(PrintableText("\xff\xfe"), "\\xff\\xfe");
  EXPECT_EQ(PrintableText("\xc0\xaf"), "\\xc0\\xaf");          // an overlong '/'
  EXPECT_EQ(PrintableText("\xed\xa0\x80"), "\\xed\\xa0\\x80"); // a surrogate
  EXPECT_EQ(PrintableText("cut \xe2\x86"), "cut \\xe2\\x86");  // a sequence cut short
}
