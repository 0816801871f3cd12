#include "clino/host/io/text_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "clino/host/errors.hpp"

namespace clino::host {

std::string read_text_file(const std::string& path, const std::string& what, std::size_t max_bytes) {
    const bool standard = path == "-";
    const int fd = standard ? 0 : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(path + ": cannot open the " + what);
    struct Closer {
        int fd;
        bool owns;
        ~Closer() {
            if (owns) ::close(fd);
        }
    } closer{fd, !standard};
    const std::string name = standard ? "<stdin>" : path;
    auto too_large = [&](const std::string& text) {
        const long line = 1 + static_cast<long>(std::count(text.begin(), text.end(), '\n'));
        return InputError(name, line,
                          "more than " + std::to_string(max_bytes) + " bytes, the limit of a " + what);
    };
    std::string text;
    char chunk[65536];
    for (;;) {
        const ssize_t n = ::read(fd, chunk, sizeof chunk);
        if (n == 0) break;
        if (n < 0) {
            if (errno == EINTR) continue;
            throw InputError(path + ": cannot read the " + what + ": " + std::strerror(errno));
        }
        const std::size_t room = max_bytes - text.size();
        if (static_cast<std::size_t>(n) > room) {
            text.append(chunk, room);
            throw too_large(text);
        }
        text.append(chunk, static_cast<std::size_t>(n));
    }
    return text;
}

}  // namespace clino::host
