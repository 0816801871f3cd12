#include "clino/host/io/line_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "clino/host/errors.hpp"

namespace clino::host {

namespace {

std::string_view without_cr(const char* data, std::size_t n) noexcept {
    if (n > 0 && data[n - 1] == '\r') --n;
    return {data, n};
}

}  // namespace

LineReader::LineReader(const std::string& path, std::size_t buffer_bytes)
    : name_(path == "-" ? std::string("<stdin>") : path), buffer_(buffer_bytes < 16 ? 16 : buffer_bytes) {
    if (path == "-") {
        fd_ = 0;
        return;
    }
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw InputError("cannot open '" + path + "': " + std::strerror(errno));
    owns_fd_ = true;
    struct stat st {};
    if (::fstat(fd_, &st) == 0 && S_ISDIR(st.st_mode)) {
        ::close(fd_);
        fd_ = -1;
        throw InputError("cannot read '" + path + "': it is a directory");
    }
}

LineReader::LineReader(int fd, std::string name, std::size_t buffer_bytes)
    : fd_(fd), name_(std::move(name)), buffer_(buffer_bytes < 16 ? 16 : buffer_bytes) {}

LineReader::~LineReader() {
    if (owns_fd_ && fd_ >= 0) ::close(fd_);
}

bool LineReader::next(std::string_view& line) {
    for (;;) {
        const char* start = buffer_.data() + begin_;
        const std::size_t available = end_ - begin_;
        const void* newline = available > 0 ? std::memchr(start, '\n', available) : nullptr;
        if (newline != nullptr) {
            const auto n = static_cast<std::size_t>(static_cast<const char*>(newline) - start);
            line = without_cr(start, n);
            if (line.size() > max_line_) too_long();
            begin_ += n + 1;
            ++line_;
            return true;
        }
        if (available > max_line_ + 1) too_long();  // + 1: room for a "\r" before the newline
        if (eof_ || !fill()) {
            if (begin_ == end_) return false;
            line = without_cr(buffer_.data() + begin_, end_ - begin_);
            if (line.size() > max_line_) too_long();
            begin_ = end_;
            ++line_;
            return true;
        }
    }
}

void LineReader::too_long() const {
    throw InputError(name_, line_ + 1,
                     "line longer than " + std::to_string(max_line_) +
                         " bytes, the limit of a line (not a text CSV file?)");
}

bool LineReader::fill() {
    // Keep the unfinished line: move it to the front, and grow when it fills the buffer.
    if (begin_ > 0) {
        std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
        end_ -= begin_;
        begin_ = 0;
    }
    if (end_ == buffer_.size()) buffer_.resize(buffer_.size() * 2);
    for (;;) {
        const ssize_t n = ::read(fd_, buffer_.data() + end_, buffer_.size() - end_);
        if (n > 0) {
            end_ += static_cast<std::size_t>(n);
            return true;
        }
        if (n == 0) {
            eof_ = true;
            return false;
        }
        if (errno != EINTR) throw InputError("cannot read '" + name_ + "': " + std::strerror(errno));
    }
}

}  // namespace clino::host
