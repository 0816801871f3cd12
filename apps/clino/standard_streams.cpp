#include "standard_streams.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "clino/host/errors.hpp"

namespace clino::app {

void hold_closed_standard_descriptors() {
    for (int fd = 0; fd <= 2; ++fd) {
        if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
        // open() returns the lowest free descriptor: this one, since those below are open.
        const int held = ::open("/dev/null", fd == 0 ? O_WRONLY : O_RDONLY);
        if (held >= 0 && held != fd) ::close(held);
    }
}

void print(const std::string& text) {
    errno = 0;
    const bool written = std::fwrite(text.data(), 1, text.size(), stdout) == text.size();
    if (!written || std::fflush(stdout) != 0 || std::ferror(stdout) != 0)
        throw host::InputError(std::string("cannot write standard output: ") +
                               (errno != 0 ? std::strerror(errno) : "write error"));
}

int finish_standard_output(bool quiet) {
    errno = 0;
    std::cout.flush();  // CLI11's --help; synchronised with stdio, so its errors show in ferror too
    const bool flushed = std::fflush(stdout) == 0;
    int error = errno;
    bool failed = !flushed || std::ferror(stdout) != 0 || !std::cout;
    // close() can report what write() did not (a network file system); nothing writes after it.
    if (::close(STDOUT_FILENO) != 0 && errno != EBADF && !failed) {
        error = errno;
        failed = true;
    }
    if (!failed) return 0;
    if (!quiet)
        std::fprintf(stderr, "clino: cannot write standard output: %s\n",
                     error != 0 ? std::strerror(error) : "write error");
    return 2;
}

}  // namespace clino::app
