// Lines of a text file or of standard input, read through one large buffer.
//
// Why not std::getline: it allocates per line and goes through iostream; at millions of rows
// per second the reader must hand out views into its own buffer and touch each byte once.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace clino::host {

class LineReader {
public:
    static constexpr std::size_t kDefaultBufferBytes = std::size_t{1} << 20;
    // The longest line accepted (without its newline), 1 MiB: a longer one (a binary file,
    // /dev/zero) is an InputError "FILE:LINE: ..." once that much is read, so memory stays
    // bounded whatever the input.
    static constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;

    // Opens `path`; "-" reads standard input. Throws InputError when it cannot be opened.
    explicit LineReader(const std::string& path, std::size_t buffer_bytes = kDefaultBufferBytes);
    // Reads an open descriptor, which stays open; `name` stands for it in messages.
    LineReader(int fd, std::string name, std::size_t buffer_bytes = kDefaultBufferBytes);
    ~LineReader();
    LineReader(const LineReader&) = delete;
    LineReader& operator=(const LineReader&) = delete;

    // The next line without its "\n" or "\r\n"; false at the end. The view is valid until
    // the next call. A last line without a newline counts as a line. Throws InputError
    // "FILE:LINE: ..." for a line longer than max_line_bytes().
    bool next(std::string_view& line);

    // 1-based number of the line last returned (0 before the first).
    long line_number() const noexcept { return line_; }
    // The path as given, or "<stdin>": the FILE of FILE:LINE messages.
    const std::string& name() const noexcept { return name_; }

    std::size_t max_line_bytes() const noexcept { return max_line_; }
    // Lowers (or raises) the line limit; for tests of the limit.
    void set_max_line_bytes(std::size_t n) noexcept { max_line_ = n; }

private:
    [[noreturn]] void too_long() const;
    bool fill();  // appends bytes from the descriptor; false at the end of the file

    int fd_ = -1;
    bool owns_fd_ = false;
    std::string name_;
    std::vector<char> buffer_;
    std::size_t begin_ = 0;  // first byte not yet handed out
    std::size_t end_ = 0;    // one past the last byte read
    bool eof_ = false;
    long line_ = 0;
    std::size_t max_line_ = kMaxLineBytes;
};

}  // namespace clino::host
