#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "clino/host/errors.hpp"
#include "clino/host/io/line_reader.hpp"
#include "host_test_support.hpp"

namespace {

using clino::host::LineReader;
using namespace clino_host_test;

std::vector<std::string> all_lines(LineReader& r) {
    std::vector<std::string> lines;
    std::string_view line;
    while (r.next(line)) lines.emplace_back(line);
    return lines;
}

TEST(LineReader, NewlinesCrLfAndALastLineWithoutNewline) {
    const int fd = pipe_with("a,b\r\n1,2\n\n3,4");
    LineReader r(fd, "pipe");
    EXPECT_EQ(all_lines(r), (std::vector<std::string>{"a,b", "1,2", "", "3,4"}));
    EXPECT_EQ(r.line_number(), 4);
    ::close(fd);
}

// Lines longer than the buffer, and lines that straddle a refill, come out whole.
TEST(LineReader, LinesAcrossAndBeyondTheBuffer) {
    std::string text;
    std::vector<std::string> want;
    for (int i = 0; i < 200; ++i) {
        want.push_back(std::string(static_cast<std::size_t>(i % 37), static_cast<char>('a' + i % 26)) +
                       std::to_string(i));
        text += want.back() + "\n";
    }
    TempFile f(text);
    LineReader r(f.path, 16);
    EXPECT_EQ(all_lines(r), want);
    EXPECT_EQ(r.line_number(), 200);
}

TEST(LineReader, MissingFileAndDirectoryAreInputErrors) {
    EXPECT_THROW(LineReader("/nonexistent/x.csv"), clino::host::InputError);
    EXPECT_THROW(LineReader("/tmp"), clino::host::InputError);
    try {
        LineReader r("/nonexistent/x.csv");
    } catch (const clino::host::InputError& e) {
        EXPECT_STREQ(e.what(), "cannot open '/nonexistent/x.csv': No such file or directory");
        EXPECT_FALSE(e.located());
    }
}

TEST(LineReader, DashIsStandardInput) {
    const int saved = ::dup(0);
    const int fd = pipe_with("x\ny\n");
    ::dup2(fd, 0);
    {
        LineReader r("-");
        EXPECT_EQ(r.name(), "<stdin>");
        EXPECT_EQ(all_lines(r), (std::vector<std::string>{"x", "y"}));
    }
    ::dup2(saved, 0);
    ::close(saved);
    ::close(fd);
}

// The line limit: a line of exactly the limit (with or without "\r\n") is read, one byte
// more is refused with the number of the line, wherever it ends.
TEST(LineReader, ALineLongerThanTheLimitIsRefusedWithItsNumber) {
    const std::string full(64, 'x');
    for (const std::size_t buffer : {std::size_t{16}, std::size_t{1024}}) {
        SCOPED_TRACE(buffer);
        const int ok = pipe_with("h\n" + full + "\r\n" + full);
        LineReader r(ok, "pipe", buffer);
        r.set_max_line_bytes(64);
        EXPECT_EQ(all_lines(r), (std::vector<std::string>{"h", full, full}));
        ::close(ok);
        for (const std::string& tail : {std::string("\n"), std::string("\r\n"), std::string()}) {
            const int bad = pipe_with("h\n" + full + "\n" + full + "y" + tail + "z\n");
            LineReader b(bad, "pipe", buffer);
            b.set_max_line_bytes(64);
            std::string_view line;
            ASSERT_TRUE(b.next(line));
            ASSERT_TRUE(b.next(line));
            try {
                b.next(line);
                ADD_FAILURE() << "a 65-byte line was accepted";
            } catch (const clino::host::InputError& e) {
                EXPECT_EQ(std::string(e.what()), "pipe:3: line longer than 64 bytes, the limit of a line (not a text CSV file?)");
            }
            ::close(bad);
        }
    }
}

// /dev/zero is one endless line of NUL bytes: the default limit (1 MiB) stops it at once.
TEST(LineReader, AnEndlessLineStopsAtTheDefaultLimit) {
    LineReader r("/dev/zero");
    EXPECT_EQ(r.max_line_bytes(), std::size_t{1} << 20);
    std::string_view line;
    EXPECT_THROW(r.next(line), clino::host::InputError);
}

}  // namespace
