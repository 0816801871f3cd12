// CommandFiles: an output that is an input, or another output, is refused before anything is
// written, whatever the spelling; devices may be shared.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <unistd.h>

#include <string>

#include "clino/host/errors.hpp"
#include "clino/host/io/command_files.hpp"
#include "host_test_support.hpp"

namespace {

using clino::host::CommandFiles;
using clino::host::UsageError;
using clino_host_test::TempFile;

// The message of the UsageError check() throws, or "" when it accepts.
std::string refusal(const CommandFiles& f) {
    try {
        f.check();
    } catch (const UsageError& e) {
        return e.what();
    }
    return "";
}

// Descriptor `fd` (0 or 1) redirected to `path` for the object's life, as a shell would.
struct Redirect {
    int fd, saved;
    Redirect(int which, const std::string& path, int flags) : fd(which), saved(::dup(which)) {
        const int f = ::open(path.c_str(), flags, 0644);
        ::dup2(f, fd);
        ::close(f);
    }
    ~Redirect() {
        ::dup2(saved, fd);
        ::close(saved);
    }
};

TEST(CommandFiles, AnOutputNamingAnInputIsRefusedInEverySpelling) {
    TempFile in("a\n", "in.csv");
    const std::string dir = in.path.substr(0, in.path.rfind('/'));
    const std::string sym = dir + "/link.csv", hard = dir + "/hard.csv";
    ASSERT_EQ(::symlink(in.path.c_str(), sym.c_str()), 0);
    ASSERT_EQ(::link(in.path.c_str(), hard.c_str()), 0);
    for (const std::string& out : {in.path, dir + "/./in.csv", dir + "/../" + dir.substr(dir.rfind('/') + 1) + "/in.csv", sym, hard}) {
        SCOPED_TRACE(out);
        EXPECT_EQ(refusal(CommandFiles().reads("input", in.path).writes("-o", out)),
                  "-o '" + out + "' is the input file; write to another file");
        EXPECT_EQ(refusal(CommandFiles().reads("--params", in.path).writes("--save-gyro-tempco", out)),
                  "--save-gyro-tempco '" + out + "' is the --params file; write to another file");
    }
    EXPECT_EQ(refusal(CommandFiles().reads("input", in.path).writes("-o", dir + "/other.csv")), "");
    ::unlink(sym.c_str());
    ::unlink(hard.c_str());
}

TEST(CommandFiles, StandardInputAndOutputAreComparedByWhatTheyAre) {
    TempFile in("a\n", "in.csv");
    {
        Redirect r(0, in.path, O_RDONLY);  // clino fuse - < in.csv --save-gyro-tempco in.csv
        EXPECT_EQ(refusal(CommandFiles().reads("input", "-").writes("--save-gyro-tempco", in.path)),
                  "--save-gyro-tempco '" + in.path + "' is the input file (standard input); write to another file");
    }
    {
        Redirect r(1, in.path, O_WRONLY | O_APPEND);  // clino tilt in.csv >> in.csv
        const std::string m = refusal(CommandFiles().reads("input", in.path).writes("-o", "-"));
        EXPECT_EQ(m, "-o (standard output) is the input file '" + in.path + "'; write to another file");
    }
}

TEST(CommandFiles, TwoOutputsMayNotBeOneFileExistingOrNot) {
    TempFile anchor("", "x");
    const std::string dir = anchor.path.substr(0, anchor.path.rfind('/'));
    const std::string fresh = dir + "/new.json";  // does not exist: compared by resolved path
    EXPECT_EQ(refusal(CommandFiles().writes("-o", fresh).writes("--save-gyro-tempco", dir + "/./new.json")),
              "-o '" + fresh + "' and --save-gyro-tempco '" + dir + "/./new.json' are the same file; write each to its "
              "own file");
    EXPECT_EQ(refusal(CommandFiles().writes("-o", anchor.path).writes("--save-gyro-tempco", anchor.path)).empty(), false);
    EXPECT_EQ(refusal(CommandFiles().writes("-o", "-").writes("--save-gyro-tempco", "-")),
              "-o (standard output) and --save-gyro-tempco (standard output) are the same file; write each to its own "
              "file");
    EXPECT_EQ(refusal(CommandFiles().writes("-o", fresh).writes("--save-gyro-tempco", dir + "/other.json")), "");
    {
        Redirect r(1, anchor.path, O_WRONLY | O_APPEND);  // clino demo --save x >> x
        EXPECT_EQ(refusal(CommandFiles().writes("--save", anchor.path).writes("standard output", "-")),
                  "--save '" + anchor.path + "' and standard output are the same file; write each to its own file");
    }
}

TEST(CommandFiles, DevicesMayBeSharedAndAbsentOptionsAreIgnored) {
    // clino fuse day1.csv --save-gyro-tempco /dev/null -o /dev/null (an example of the help)
    EXPECT_EQ(refusal(CommandFiles().reads("input", "/dev/null").writes("-o", "/dev/null").writes("--save", "/dev/null")),
              "");
    EXPECT_EQ(refusal(CommandFiles().reads("--cal", "").writes("-o", "").writes("--save", "")), "");
    EXPECT_EQ(refusal(CommandFiles().reads("input", "/no/such/file").writes("-o", "/no/such/file2")), "");
}

}  // namespace
