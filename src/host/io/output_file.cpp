#include "clino/host/io/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "clino/host/errors.hpp"
#include "clino/host/io/command_files.hpp"

namespace clino::host {

namespace {

std::string folder_of(const std::string& path) {
    const auto slash = path.rfind('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

// The mode a plain open(O_CREAT, 0666) would give: mkstemp makes files 0600.
mode_t default_file_mode() {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    return static_cast<mode_t>(0666 & ~mask);
}

// Temporary files not yet committed, for the signal handler: a killed command (Ctrl-C, kill,
// a closed terminal) must not leave a hidden partial file behind. Fixed slots of plain
// characters, because a handler may only call async-signal-safe functions (unlink).
constexpr int kPendingSlots = 16;
constexpr std::size_t kPendingPathBytes = 4096;
enum : int { kSlotFree = 0, kSlotWriting = 1, kSlotReady = 2 };
struct PendingSlot {
    std::atomic<int> state{kSlotFree};
    char path[kPendingPathBytes];
};
PendingSlot g_pending[kPendingSlots];

extern "C" void remove_pending_and_reraise(int sig) {
    for (PendingSlot& s : g_pending)
        if (s.state.load() == kSlotReady) ::unlink(s.path);
    std::signal(sig, SIG_DFL);  // then die of the signal, as the caller expects
    std::raise(sig);
}

void install_cleanup_handlers() {
    static const bool installed = [] {
        for (int sig : terminating_signals()) {
            struct sigaction old {};
            ::sigaction(sig, nullptr, &old);
            if ((old.sa_flags & SA_SIGINFO) != 0 || old.sa_handler != SIG_DFL)
                continue;  // ignored or handled by the embedding program
            struct sigaction sa {};
            sa.sa_handler = remove_pending_and_reraise;
            sigfillset(&sa.sa_mask);  // one cleanup at a time; the re-raised signal waits for the return
            ::sigaction(sig, &sa, nullptr);
        }
        return true;
    }();
    (void)installed;
}

// Returns the slot, or -1 when all are taken or the path is too long (then only the normal
// error path cleans up). The handler reads a slot only once its path is complete.
int register_pending(const std::string& path) {
    if (path.size() >= kPendingPathBytes) return -1;
    install_cleanup_handlers();
    for (int i = 0; i < kPendingSlots; ++i) {
        int expected = kSlotFree;
        if (!g_pending[i].state.compare_exchange_strong(expected, kSlotWriting)) continue;
        std::memcpy(g_pending[i].path, path.c_str(), path.size() + 1);
        g_pending[i].state.store(kSlotReady);
        return i;
    }
    return -1;
}

void unregister_pending(int slot) {
    if (slot >= 0) g_pending[slot].state.store(kSlotFree);
}

}  // namespace

const std::vector<int>& terminating_signals() {
    static const std::vector<int> signals = [] {
        // Every signal whose default action ends the process (signal(7)); SIGKILL and SIGSTOP
        // cannot be caught. Faults (SIGSEGV, SIGABRT, ...) clean up too.
        std::vector<int> s{SIGHUP,  SIGINT,  SIGQUIT,   SIGILL,  SIGTRAP, SIGABRT, SIGBUS,  SIGFPE,
                           SIGUSR1, SIGSEGV, SIGUSR2,   SIGPIPE, SIGALRM, SIGTERM, SIGXCPU, SIGXFSZ,
                           SIGVTALRM, SIGPROF, SIGSYS};
#ifdef SIGSTKFLT
        s.push_back(SIGSTKFLT);
#endif
#ifdef SIGIO
        s.push_back(SIGIO);
#endif
#ifdef SIGPWR
        s.push_back(SIGPWR);
#endif
        for (int r = SIGRTMIN; r <= SIGRTMAX; ++r) s.push_back(r);
        return s;
    }();
    return signals;
}

namespace {

bool stat_of(const std::string& path, int std_fd, struct stat& st) {
    return path == "-" ? ::fstat(std_fd, &st) == 0 : ::stat(path.c_str(), &st) == 0;
}

}  // namespace

OutputFile::OutputFile(const std::string& path) {
    if (path == "-") {
        fd_ = 1;
        name_ = "<stdout>";
        standard_ = true;
        return;
    }
    name_ = path;
    struct stat st {};
    const bool exists = ::stat(path.c_str(), &st) == 0;  // follows symbolic links
    if (exists && S_ISDIR(st.st_mode)) throw InputError("cannot write '" + path + "': it is a directory");
    if (exists && !S_ISREG(st.st_mode)) {
        // A device, FIFO or socket (/dev/null, /dev/stdout, a named pipe): write to it as it is.
        // Renaming a file over it would replace the device node itself.
        fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
        if (fd_ < 0) throw InputError("cannot write '" + path + "': " + std::strerror(errno));
        return;
    }
    // Through a symbolic link the file it names is replaced, in its own folder, and the link stays.
    std::string target = path;
    if (exists) {
        if (char* real = ::realpath(path.c_str(), nullptr)) {
            target = real;
            std::free(real);
        }
    }
    std::string pattern = folder_of(target) + "/.clino-XXXXXX";
    fd_ = ::mkstemp(pattern.data());
    if (fd_ < 0) throw InputError("cannot write to the folder of '" + path + "': " + std::strerror(errno));
    temp_path_ = pattern;
    target_path_ = target;
    pending_slot_ = register_pending(temp_path_);
    // A replaced file keeps its permissions; a new one gets those a plain open() would give.
    ::fchmod(fd_, exists ? static_cast<mode_t>(st.st_mode & 07777) : default_file_mode());
}

OutputFile::~OutputFile() {
    if (temp_path_.empty()) {
        if (fd_ > 2) ::close(fd_);
        return;
    }
    if (committed_) return;
    if (fd_ >= 0) ::close(fd_);
    ::unlink(temp_path_.c_str());
    unregister_pending(pending_slot_);
}

void OutputFile::write(const char* data, std::size_t n) {
    while (n > 0) {
        const ssize_t w = ::write(fd_, data, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            throw InputError("cannot write " + (standard_ ? std::string("standard output") : "'" + name_ + "'") +
                             ": " + std::strerror(errno));
        }
        data += w;
        n -= static_cast<std::size_t>(w);
    }
}

void OutputFile::commit() {
    if (committed_) return;
    if (temp_path_.empty()) {
        committed_ = true;
        if (fd_ > 2) {  // a device or FIFO opened by name: its close can still report an error
            const int closed = ::close(fd_);
            fd_ = -1;
            if (closed != 0) throw InputError("cannot write '" + name_ + "': " + std::strerror(errno));
        }
        return;
    }
    const int closed = ::close(fd_);
    fd_ = -1;
    if (closed != 0) throw InputError("cannot write '" + name_ + "': " + std::strerror(errno));
    const bool renamed = ::rename(temp_path_.c_str(), target_path_.c_str()) == 0;
    const int e = errno;
    unregister_pending(pending_slot_);
    committed_ = true;  // nothing left to clean up
    if (!renamed) {
        ::unlink(temp_path_.c_str());
        throw InputError("cannot create '" + name_ + "': " + std::strerror(e));
    }
}

bool same_file(const std::string& a, const std::string& b) {
    struct stat sa {};
    struct stat sb {};
    if (!stat_of(a, 0, sa) || !stat_of(b, 1, sb)) return false;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

void refuse_overwriting_input(const std::string& input, const std::string& output, const std::string& option) {
    CommandFiles().reads("input", input).writes(option, output).check();
}

}  // namespace clino::host
