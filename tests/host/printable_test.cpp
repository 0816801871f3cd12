// printable(): control characters and terminal escapes shown as \xNN, UTF-8 text kept.
#include <gtest/gtest.h>

#include <string>

#include "clino/host/io/printable.hpp"

namespace {

using clino::host::printable;

TEST(Printable, PlainAndUtf8TextStaysAsItIs) {
    EXPECT_EQ(printable("log 2024-01-01.csv, col 'acc_x_g'"), "log 2024-01-01.csv, col 'acc_x_g'");
    EXPECT_EQ(printable("donn\xc3\xa9" "es \xe2\x86\x92 \xf0\x9f\x93\x88.csv"), "donn\xc3\xa9" "es \xe2\x86\x92 \xf0\x9f\x93\x88.csv");
    EXPECT_EQ(printable(""), "");
}

TEST(Printable, C0ControlsAndDelAreEscaped) {
    EXPECT_EQ(printable("a\x1b[31mred\x1b[0m.csv"), "a\\x1b[31mred\\x1b[0m.csv");
    EXPECT_EQ(printable(std::string("x\0y", 3)), "x\\x00y");
    EXPECT_EQ(printable("l1\nl2\r\t\x07\x7f"), "l1\\x0al2\\x0d\\x09\\x07\\x7f");
}

TEST(Printable, C1ControlsAndBrokenUtf8AreEscaped) {
    EXPECT_EQ(printable("\xc2\x9b" "2J"), "\\xc2\\x9b2J");        // U+009B, CSI in UTF-8
    EXPECT_EQ(printable("\x9b" "2J"), "\\x9b2J");                 // a lone CSI byte
    EXPECT_EQ(printable("\xc3"), "\\xc3");                        // truncated sequence
    EXPECT_EQ(printable("\xc0\xaf"), "\\xc0\\xaf");               // overlong '/'
    EXPECT_EQ(printable("\xed\xa0\x80"), "\\xed\\xa0\\x80");      // a surrogate
    EXPECT_EQ(printable("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // beyond U+10FFFF
    EXPECT_EQ(printable("\xc2\xa0"), "\xc2\xa0");                 // U+00A0 is printable
}

}  // namespace
