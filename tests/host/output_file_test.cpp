#include <gtest/gtest.h>
#include <dirent.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <algorithm>
#include <csignal>
#include <vector>

#include <fstream>
#include <sstream>

#include "clino/host/errors.hpp"
#include "clino/host/io/csv_writer.hpp"
#include "clino/host/io/output_file.hpp"
#include "host_test_support.hpp"

namespace {

using namespace clino::host;
using clino_host_test::TempFile;

std::string slurp(const std::string& path) {
    std::ifstream f(path);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

int entries(const std::string& dir) {
    int n = 0;
    if (DIR* d = ::opendir(dir.c_str())) {
        while (const dirent* e = ::readdir(d)) n += e->d_name[0] == '.' && (e->d_name[1] == 0 || e->d_name[1] == '.') ? 0 : 1;
        ::closedir(d);
    }
    return n;
}

TEST(OutputFile, AppearsOnlyOnCommit) {
    TempFile anchor("x");
    const std::string dir = anchor.path.substr(0, anchor.path.rfind('/'));
    const std::string path = dir + "/out.csv";
    {
        OutputFile f(path);
        f.write("a,b\n", 4);
        struct stat st {};
        EXPECT_NE(::stat(path.c_str(), &st), 0);  // not yet
        EXPECT_EQ(entries(dir), 2);                // the input and the temporary file
        f.commit();
    }
    EXPECT_EQ(slurp(path), "a,b\n");
    struct stat st {};
    ASSERT_EQ(::stat(path.c_str(), &st), 0);
    const mode_t mask = ::umask(0);
    ::umask(mask);
    EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);  // as a plain open() would make it
    ::unlink(path.c_str());
}

TEST(OutputFile, WithoutCommitNothingIsLeftAndAnOldFileStays) {
    TempFile old("old contents\n", "out.csv");
    const std::string dir = old.path.substr(0, old.path.rfind('/'));
    {
        OutputFile f(old.path);
        f.write("partial", 7);
    }
    EXPECT_EQ(slurp(old.path), "old contents\n");
    EXPECT_EQ(entries(dir), 1);
}

TEST(OutputFile, UnwritableFolderIsAnInputError) {
    EXPECT_THROW(OutputFile("/nonexistent-folder/out.csv"), InputError);
}

TEST(OutputFile, AReplacedFileKeepsItsPermissions) {
    TempFile old("old\n", "out.csv");
    ASSERT_EQ(::chmod(old.path.c_str(), 0640), 0);
    {
        OutputFile f(old.path);
        f.write("new\n", 4);
        f.commit();
    }
    struct stat st {};
    ASSERT_EQ(::stat(old.path.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0640u);
    EXPECT_EQ(slurp(old.path), "new\n");
}

// Writing through a symbolic link replaces the file it names and keeps the link.
TEST(OutputFile, ThroughASymbolicLinkTheLinkStays) {
    TempFile real("old\n", "real.csv");
    const std::string dir = real.path.substr(0, real.path.rfind('/'));
    const std::string link = dir + "/link.csv";
    ASSERT_EQ(::symlink(real.path.c_str(), link.c_str()), 0);
    {
        OutputFile f(link);
        f.write("new\n", 4);
        f.commit();
    }
    struct stat st {};
    ASSERT_EQ(::lstat(link.c_str(), &st), 0);
    EXPECT_TRUE(S_ISLNK(st.st_mode));
    EXPECT_EQ(slurp(real.path), "new\n");
    EXPECT_EQ(entries(dir), 2);  // the file and the link, no temporary file
    ::unlink(link.c_str());
}

// A FIFO (like a device such as /dev/null) is written as it is: renaming a file over it would
// replace the node itself. A FIFO of the test's own, so that a failure cannot harm /dev.
TEST(OutputFile, AFifoIsWrittenNotReplaced) {
    TempFile anchor("x");
    const std::string dir = anchor.path.substr(0, anchor.path.rfind('/'));
    const std::string fifo = dir + "/pipe.csv";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    // The read end first, non-blocking, so that opening the write end does not wait and a
    // failing implementation cannot hang the test.
    const int read_end = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);
    ASSERT_GE(read_end, 0);
    {
        OutputFile f(fifo);
        EXPECT_EQ(f.temp_path(), "");
        f.write("a,b\n", 4);
        f.commit();
    }
    char buf[16] = {};
    const ssize_t n = ::read(read_end, buf, sizeof buf);
    ::close(read_end);
    EXPECT_EQ(std::string(buf, n > 0 ? static_cast<std::size_t>(n) : 0u), "a,b\n");
    struct stat st {};
    ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
    EXPECT_TRUE(S_ISFIFO(st.st_mode));
    EXPECT_EQ(entries(dir), 2);  // the anchor and the FIFO
    ::unlink(fifo.c_str());
}

TEST(OutputFile, AFolderIsAnInputError) {
    TempFile anchor("x");
    EXPECT_THROW(OutputFile(anchor.path.substr(0, anchor.path.rfind('/'))), InputError);
}

TEST(OutputFile, SameFileSeesThroughSpellingsAndLinks) {
    TempFile f("data");
    const std::string dir = f.path.substr(0, f.path.rfind('/'));
    const std::string sym = dir + "/sym.csv", hard = dir + "/hard.csv";
    ASSERT_EQ(::symlink(f.path.c_str(), sym.c_str()), 0);
    ASSERT_EQ(::link(f.path.c_str(), hard.c_str()), 0);
    EXPECT_TRUE(same_file(f.path, dir + "/./in.csv"));
    EXPECT_TRUE(same_file(f.path, sym));
    EXPECT_TRUE(same_file(f.path, hard));
    EXPECT_FALSE(same_file(f.path, dir + "/other.csv"));
    EXPECT_THROW(refuse_overwriting_input(f.path, hard), UsageError);
    EXPECT_NO_THROW(refuse_overwriting_input(f.path, dir + "/other.csv"));
    EXPECT_NO_THROW(refuse_overwriting_input(f.path, "-"));
    ::unlink(sym.c_str());
    ::unlink(hard.c_str());
}

// A command killed while writing leaves neither the target nor its hidden temporary file.
// The child writes, then sends itself each signal; the parent checks the folder. A signal this
// process inherited as ignored (SIGHUP under nohup) is left alone by the library, by design,
// and is not tested.
TEST(OutputFile, KilledWriterLeavesNothingBehind) {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        struct sigaction now {};
        ::sigaction(sig, nullptr, &now);
        if (now.sa_handler == SIG_IGN) {
            std::printf("signal %d is ignored by this process (nohup?): not tested\n", sig);
            continue;
        }
        TempFile anchor("x");
        const std::string dir = anchor.path.substr(0, anchor.path.rfind('/'));
        const std::string path = dir + "/out.csv";
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            OutputFile f(path);
            f.write("a,b\n", 4);
            OutputFile g(dir + "/second.csv");  // two pending at once
            g.write("c\n", 2);
            ::kill(::getpid(), sig);
            ::_exit(0);  // not reached: the signal's default action ends the process
        }
        int status = 0;
        ASSERT_EQ(::waitpid(child, &status, 0), child);
        ASSERT_TRUE(WIFSIGNALED(status)) << "signal " << sig;
        EXPECT_EQ(WTERMSIG(status), sig);
        EXPECT_EQ(entries(dir), 1) << "only the anchor file may remain (signal " << sig << ")";
        EXPECT_NE(::access(anchor.path.c_str(), F_OK), -1);
    }
}

// Every signal whose default action ends the process removes the temporary files too (SIGPIPE
// from a closed pipe, SIGXFSZ from `ulimit -f`, SIGUSR1, SIGALRM, faults, real-time signals).
// The list is checked against signal(7) here, independently of the library's.
TEST(OutputFile, EveryTerminatingSignalLeavesNothingBehind) {
    std::vector<int> expected{SIGHUP,  SIGINT,  SIGQUIT, SIGILL,  SIGTRAP, SIGABRT,   SIGBUS,  SIGFPE,
                              SIGUSR1, SIGSEGV, SIGUSR2, SIGPIPE, SIGALRM, SIGTERM,   SIGXCPU, SIGXFSZ,
                              SIGVTALRM, SIGPROF, SIGSYS, SIGSTKFLT, SIGIO, SIGPWR, SIGRTMIN, SIGRTMAX};
    const std::vector<int>& handled = terminating_signals();
    for (int sig : expected)
        EXPECT_NE(std::find(handled.begin(), handled.end(), sig), handled.end()) << "signal " << sig << " not handled";
    for (int sig : handled) {
        struct sigaction now {};
        ::sigaction(sig, nullptr, &now);
        if (now.sa_handler != SIG_DFL) continue;  // ignored or taken by this test process: left alone by design
        TempFile anchor("x");
        const std::string dir = anchor.path.substr(0, anchor.path.rfind('/'));
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            const struct rlimit no_core {0, 0};
            ::setrlimit(RLIMIT_CORE, &no_core);  // SIGSEGV, SIGABRT, ... would dump core
            OutputFile f(dir + "/out.csv");
            f.write("a,b\n", 4);
            ::kill(::getpid(), sig);
            ::_exit(0);
        }
        int status = 0;
        ASSERT_EQ(::waitpid(child, &status, 0), child);
        ASSERT_TRUE(WIFSIGNALED(status)) << "signal " << sig;
        EXPECT_EQ(WTERMSIG(status), sig);
        EXPECT_EQ(entries(dir), 1) << "a temporary file remains after signal " << sig;
    }
}

// Committed files are no longer the handler's: a later signal must not remove them.
TEST(OutputFile, SignalAfterCommitKeepsTheFile) {
    TempFile anchor("x");
    const std::string dir = anchor.path.substr(0, anchor.path.rfind('/'));
    const std::string path = dir + "/kept.csv";
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        OutputFile f(path);
        f.write("a\n", 2);
        f.commit();
        ::kill(::getpid(), SIGTERM);
        ::_exit(0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status));
    EXPECT_EQ(slurp(path), "a\n");
    EXPECT_EQ(entries(dir), 2);
    ::unlink(path.c_str());
}

TEST(CsvWriter, CommasNewlinesAndLongRows) {
    TempFile anchor("x");
    const std::string path = anchor.path + ".out";
    {
        OutputFile f(path);
        CsvWriter w(f, 4096);
        w.header({"a", "b", "c"});
        for (int i = 0; i < 1000; ++i) {
            w.number(i * 0.5, 7);
            w.empty();
            w.integer(static_cast<std::uint64_t>(i));
            w.end_row();
        }
        w.text(std::string(10000, 'x'));  // longer than the buffer
        w.end_row();
        w.finish();
    }
    const std::string s = slurp(path);
    EXPECT_EQ(s.substr(0, 23), "a,b,c\n0,,0\n0.5,,1\n1,,2\n");
    EXPECT_NE(s.find("\n499.5,,999\n"), std::string::npos);
    EXPECT_EQ(s.substr(s.size() - 3), "xx\n");
    ::unlink(path.c_str());
}

}  // namespace
