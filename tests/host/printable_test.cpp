// printable(): control characters and terminal escapes shown as \xNN, UTF-8 text kept.
#include <gtest/gtest.h>
#include <iconv.h>

#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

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

// Any bytes: the result holds no C0 control and no DEL, is valid UTF-8 (checked by glibc's
// iconv, not by the code under test) and holds no C1 control; text without anything to escape
// comes out unchanged.
TEST(Printable, AnyBytesComeOutAsValidUtf8WithoutControls) {
    iconv_t to_utf32 = ::iconv_open("UTF-32LE", "UTF-8");
    ASSERT_NE(to_utf32, reinterpret_cast<iconv_t>(-1));
    std::mt19937_64 rng(9);
    const std::string pieces[] = {"\x1b", "\xc2\x9b", "\xc3\xa9", "\xe2\x82\xac", "\xf0\x9f\x98\x80", "\xed\xa0", "a", "\\"};
    for (int k = 0; k < 20000; ++k) {
        std::string in;
        const int n = static_cast<int>(rng() % 24);
        for (int i = 0; i < n; ++i) {
            if (rng() % 3 == 0) in += pieces[rng() % 8];
            else in += static_cast<char>(static_cast<unsigned char>(rng() % 256));
        }
        const std::string out = printable(in);
        for (char ch : out) {
            const auto c = static_cast<unsigned char>(ch);
            ASSERT_TRUE(c >= 0x20 && c != 0x7f) << "case " << k;
        }
        std::string copy = out;
        std::vector<char> wide(4 * copy.size() + 4);
        char* src = copy.data();
        std::size_t src_left = copy.size();
        char* dst = wide.data();
        std::size_t dst_left = wide.size();
        ASSERT_NE(::iconv(to_utf32, &src, &src_left, &dst, &dst_left), static_cast<std::size_t>(-1)) << "case " << k;
        for (const char* p = wide.data(); p < dst; p += 4) {
            std::uint32_t cp = 0;
            std::memcpy(&cp, p, 4);
            ASSERT_FALSE(cp >= 0x80 && cp <= 0x9f) << "case " << k;
        }
        bool clean = true;  // nothing to escape: ASCII printable only
        for (char ch : in) {
            const auto c = static_cast<unsigned char>(ch);
            clean = clean && c >= 0x20 && c < 0x7f;
        }
        if (clean) {
            ASSERT_EQ(out, in);
        }
    }
    ::iconv_close(to_utf32);
}

}  // namespace
