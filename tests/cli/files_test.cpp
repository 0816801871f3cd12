// Files: no command overwrites a file it reads or writes two outputs into one file (a row per
// command and option pair), a full or closed standard output is an error, inputs have size
// limits, no signal leaves a temporary file, numeric flags are finite, and messages show
// control characters escaped.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

using namespace clino_cli_test;

struct Shell {
    int status = -1;
    std::string err;
};

// Runs "cd DIR && clino ARGS" through the shell. ARGS may redirect standard output itself
// (">> FILE", ">&-", "> /dev/full"); otherwise it goes to a file outside DIR.
Shell sh(const std::string& dir, const std::string& args, const std::string& prefix = "") {
    const std::string io = temp_dir();
    const bool own_stdout = args.find('>') != std::string::npos;
    const std::string command = "cd '" + dir + "' && " + prefix + "'" + kExe + "' " + args +
                                (own_stdout ? "" : " > '" + io + "/stdout'") + " 2> '" + io + "/stderr'";
    const int raw = std::system(command.c_str());
    Shell r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.err = read_file(io + "/stderr");
    ::unlink((io + "/stdout").c_str());
    ::unlink((io + "/stderr").c_str());
    ::rmdir(io.c_str());
    return r;
}

// A folder with an IMU log (in.csv, in2.csv), a symbolic link to it, small JSON files, and
// earlier outputs; removed with the object.
struct Folder {
    std::string dir = temp_dir();
    Folder() {
        const Result made = run("simulate --sensor ideal --profile static --duration 5 -o '" + dir + "/in.csv'");
        EXPECT_EQ(made.status, 0) << made.err;
        write_file(dir + "/in2.csv", read_file(dir + "/in.csv"));
        write_file(dir + "/in.png", read_file(dir + "/in.csv"));  // a log named like a figure, for --plot
        EXPECT_EQ(::symlink("in.csv", (dir + "/link.csv").c_str()), 0);
        for (const char* name : {"cal.json", "p.json", "g.json", "part.json"}) write_file(dir + "/" + name, "{}\n");
        for (const char* name : {"out.csv", "out.png", "out.json", "g2.json"}) write_file(dir + "/" + name, "earlier\n");
    }
    ~Folder() {
        for (const std::string& n : list_dir(dir)) ::unlink((dir + "/" + n).c_str());
        ::rmdir(dir.c_str());
    }
    std::map<std::string, std::string> contents() const {
        std::map<std::string, std::string> m;
        for (const std::string& n : list_dir(dir)) m[n] = read_file(dir + "/" + n);
        return m;
    }
};

struct Collision {
    const char* args;     // run from the folder
    const char* message;  // the one-line refusal, after "clino: "
};

// Every command's readable x writable options, and its outputs against each other. Standard
// output counts as an output: ">> FILE" appends it to FILE without the shell truncating FILE.
const Collision kCollisions[] = {
    // tilt: input, --cal x -o, standard output
    {"tilt in.csv -o in.csv", "-o 'in.csv' is the input file; write to another file"},
    {"tilt in.csv -o link.csv", "-o 'link.csv' is the input file; write to another file"},
    {"tilt - -o in.csv < in.csv", "-o 'in.csv' is the input file (standard input); write to another file"},
    {"tilt in.csv --cal cal.json -o cal.json", "-o 'cal.json' is the --cal file; write to another file"},
    {"tilt in.csv >> in.csv", "-o (standard output) is the input file 'in.csv'; write to another file"},
    {"tilt in.csv --cal cal.json >> cal.json", "-o (standard output) is the --cal file 'cal.json'; write to another file"},
    {"tilt - < in.csv >> in.csv", "-o (standard output) is the input file (standard input); write to another file"},
    // fuse: input, --params, --cal, --gyro-tempco x -o, --save-gyro-tempco, standard output
    {"fuse in.csv -o in.csv", "-o 'in.csv' is the input file; write to another file"},
    {"fuse - -o in.csv < in.csv", "-o 'in.csv' is the input file (standard input); write to another file"},
    {"fuse in.csv --save-gyro-tempco in.csv -o out.csv",
     "--save-gyro-tempco 'in.csv' is the input file; write to another file"},
    {"fuse in.csv --save-gyro-tempco link.csv -o out.csv",
     "--save-gyro-tempco 'link.csv' is the input file; write to another file"},
    {"fuse - --save-gyro-tempco in.csv < in.csv",
     "--save-gyro-tempco 'in.csv' is the input file (standard input); write to another file"},
    {"fuse in.csv --params p.json -o p.json", "-o 'p.json' is the --params file; write to another file"},
    {"fuse in.csv --params p.json --save-gyro-tempco p.json -o out.csv",
     "--save-gyro-tempco 'p.json' is the --params file; write to another file"},
    {"fuse in.csv --cal cal.json -o cal.json", "-o 'cal.json' is the --cal file; write to another file"},
    {"fuse in.csv --cal cal.json --save-gyro-tempco cal.json -o out.csv",
     "--save-gyro-tempco 'cal.json' is the --cal file; write to another file"},
    {"fuse in.csv --gyro-tempco g.json -o g.json", "-o 'g.json' is the --gyro-tempco file; write to another file"},
    {"fuse in.csv --gyro-tempco g.json --save-gyro-tempco g.json -o out.csv",
     "--save-gyro-tempco 'g.json' is the --gyro-tempco file; write to another file"},
    {"fuse in.csv >> in.csv", "-o (standard output) is the input file 'in.csv'; write to another file"},
    {"fuse - < in.csv >> in.csv", "-o (standard output) is the input file (standard input); write to another file"},
    {"fuse in.csv --params p.json >> p.json",
     "-o (standard output) is the --params file 'p.json'; write to another file"},
    {"fuse in.csv --cal cal.json >> cal.json", "-o (standard output) is the --cal file 'cal.json'; write to another file"},
    {"fuse in.csv --gyro-tempco g.json >> g.json",
     "-o (standard output) is the --gyro-tempco file 'g.json'; write to another file"},
    {"fuse in.csv --save-gyro-tempco new.json -o new.json",
     "-o 'new.json' and --save-gyro-tempco 'new.json' are the same file; write each to its own file"},
    {"fuse in.csv --save-gyro-tempco out.csv -o ./out.csv",
     "-o './out.csv' and --save-gyro-tempco 'out.csv' are the same file; write each to its own file"},
    {"fuse in.csv --save-gyro-tempco -",
     "-o (standard output) and --save-gyro-tempco (standard output) are the same file; write each to its own file"},
    {"fuse in.csv --save-gyro-tempco g2.json >> g2.json",
     "-o (standard output) and --save-gyro-tempco 'g2.json' are the same file; write each to its own file"},
    // calibrate: inputs, --base x -o, the report on standard output
    {"calibrate --method zero in.csv -o in.csv", "-o 'in.csv' is the input file; write to another file"},
    {"calibrate --method zero in.csv in2.csv -o in2.csv", "-o 'in2.csv' is the input file; write to another file"},
    {"calibrate --method zero - -o in.csv < in.csv",
     "-o 'in.csv' is the input file (standard input); write to another file"},
    {"calibrate --method zero in.csv --base cal.json -o cal.json",
     "-o 'cal.json' is the --base file; write to another file"},
    {"calibrate --method zero in.csv >> in.csv", "standard output is the input file 'in.csv'; write to another file"},
    {"calibrate --method zero - < in.csv >> in.csv",
     "standard output is the input file (standard input); write to another file"},
    {"calibrate --method zero in.csv --base cal.json >> cal.json",
     "standard output is the --base file 'cal.json'; write to another file"},
    {"calibrate --method zero in.csv -o out.json >> out.json",
     "-o 'out.json' and standard output are the same file; write each to its own file"},
    // fuse: --sensor FILE x --save-gyro-tempco, -o
    {"fuse in.csv --sensor part.json --save-gyro-tempco part.json -o out.csv",
     "--save-gyro-tempco 'part.json' is the --sensor file; write to another file"},
    {"fuse in.csv --sensor part.json -o part.json", "-o 'part.json' is the --sensor file; write to another file"},
    // simulate: --sensor FILE x -o, standard output
    {"simulate --sensor part.json -o part.json", "-o 'part.json' is the --sensor file; write to another file"},
    {"simulate --sensor part.json >> part.json",
     "-o (standard output) is the --sensor file 'part.json'; write to another file"},
    // budget: --sensor FILE, --compare FILEs x standard output
    {"budget --sensor part.json >> part.json",
     "standard output is the --sensor file 'part.json'; write to another file"},
    {"budget --compare IIS2ICLX,part.json >> part.json",
     "standard output is the --compare file 'part.json'; write to another file"},
    // noise: input x --plot, standard output
    {"noise in.png --plot in.png", "--plot 'in.png' is the input file; write to another file"},
    {"noise - --plot in.png < in.png", "--plot 'in.png' is the input file (standard input); write to another file"},
    {"noise in.csv >> in.csv", "standard output is the input file 'in.csv'; write to another file"},
    {"noise - < in.csv >> in.csv", "standard output is the input file (standard input); write to another file"},
    {"noise in.csv --plot out.png >> out.png",
     "--plot 'out.png' and standard output are the same file; write each to its own file"},
    // demo: --save x the report on standard output
    {"demo --save -", "--save (standard output) and standard output are the same file; write each to its own file"},
    {"demo --save out.csv >> out.csv",
     "--save 'out.csv' and standard output are the same file; write each to its own file"},
};

TEST(Files, EveryOutputThatIsAnInputOrAnotherOutputIsRefusedBeforeAnythingIsWritten) {
    for (const Collision& c : kCollisions) {
        SCOPED_TRACE(c.args);
        Folder f;
        const auto before = f.contents();
        const Shell r = sh(f.dir, c.args);
        EXPECT_EQ(r.status, 2);
        EXPECT_EQ(r.err, std::string("clino: ") + c.message + "\n");
        EXPECT_EQ(f.contents(), before);  // every file as it was, no temporary, no new file
    }
}

// The sensor database is read by `simulate --sensor NAME` and by `budget`: its files are inputs.
TEST(Files, TheSensorDatabaseIsNeverOverwritten) {
    Folder f;
    ASSERT_EQ(::mkdir((f.dir + "/db").c_str(), 0755), 0);
    const std::string part = read_file(kData + "/../../../data/sensors/iis2iclx.json");
    ASSERT_FALSE(part.empty());
    write_file(f.dir + "/db/iis2iclx.json", part);
    const std::string env = "CLINO_SENSOR_DIR=db ";
    const Shell sim = sh(f.dir, "simulate --sensor iis2iclx --duration 1 -o db/iis2iclx.json", env);
    EXPECT_EQ(sim.status, 2);
    EXPECT_EQ(sim.err, "clino: -o 'db/iis2iclx.json' is the sensor database file; write to another file\n");
    const Shell budget = sh(f.dir, "budget --sensor IIS2ICLX >> db/iis2iclx.json", env);
    EXPECT_EQ(budget.status, 2);
    EXPECT_EQ(budget.err,
              "clino: standard output is the sensor database file 'db/iis2iclx.json'; write to another file\n");
    EXPECT_EQ(read_file(f.dir + "/db/iis2iclx.json"), part);
    EXPECT_EQ(sh(f.dir, "simulate --sensor iis2iclx --duration 1 -o sim.csv", env).status, 0);
    ::unlink((f.dir + "/db/iis2iclx.json").c_str());
    ::rmdir((f.dir + "/db").c_str());
}

// The checks refuse only collisions: devices may be shared, and the help's own examples run.
TEST(Files, DistinctOutputsAndSharedDevicesAreAccepted) {
    Folder f;
    EXPECT_EQ(sh(f.dir, "fuse in.csv --save-gyro-tempco /dev/null -o /dev/null").status, 0);
    EXPECT_EQ(sh(f.dir, "fuse in.csv --save-gyro-tempco gyro.json -o fused.csv").status, 0);
    EXPECT_TRUE(exists(f.dir + "/gyro.json") && exists(f.dir + "/fused.csv"));
    EXPECT_EQ(sh(f.dir, "tilt - -o angles.csv < in.csv").status, 0);
    EXPECT_EQ(sh(f.dir, "demo --save demo.csv").status, 0);
    EXPECT_EQ(sh(f.dir, "calibrate --method zero in.csv -o -").status, 0);  // the report goes to standard error
}

// Standard output that cannot be written: a full device, or a descriptor closed by the shell.
TEST(Files, AFullOrClosedStandardOutputIsAnError) {
    Folder f;
    const char* commands[] = {"budget --sensor IIS2ICLX", "budget --requirement 0.1", "demo", "noise in.csv",
                              "simulate --list", "simulate --duration 1", "calibrate --method zero in.csv",
                              "tilt in.csv", "fuse in.csv", "fuse --print-params", "--help"};
    for (const char* c : commands) {
        SCOPED_TRACE(c);
        EXPECT_EQ(sh(f.dir, std::string(c) + " > /dev/null").status, 0);  // the command itself succeeds
        for (const char* redirect : {" > /dev/full", " >&-"}) {
            SCOPED_TRACE(redirect);
            const Shell r = sh(f.dir, c + std::string(redirect));
            EXPECT_EQ(r.status, 2);
            EXPECT_EQ(count_lines(r.err), 1) << r.err;
            EXPECT_NE(r.err.find("cannot write"), std::string::npos) << r.err;
        }
    }
}

// The calibration file appears only after its report has been written.
TEST(Files, ACalibrationWhoseReportIsLostIsNotWritten) {
    Folder f;
    EXPECT_EQ(sh(f.dir, "calibrate --method zero in.csv -o zero.json > /dev/full").status, 2);
    EXPECT_FALSE(exists(f.dir + "/zero.json"));
    EXPECT_EQ(sh(f.dir, "calibrate --method zero in.csv -o zero.json").status, 0);
    EXPECT_TRUE(exists(f.dir + "/zero.json"));
}

// With standard output closed, a file the command opens must not take its descriptor: the
// CSV would go into it.
TEST(Files, AClosedStandardOutputIsNeverReusedForAFile) {
    Folder f;
    const std::string before = read_file(f.dir + "/in.csv");
    EXPECT_EQ(sh(f.dir, "tilt in.csv >&-").status, 2);
    EXPECT_EQ(read_file(f.dir + "/in.csv"), before);
    EXPECT_EQ(sh(f.dir, "tilt in.csv -o angles.csv >&-").status, 0);
    EXPECT_EQ(read_file(f.dir + "/angles.csv").rfind("time_s,theta_deg", 0), 0u);
}

// /dev/zero (one endless line of NUL bytes) as every kind of input fails at once with the
// file named, within 256 MB of address space (it used to grow a buffer until memory ran out).
// AddressSanitizer reserves terabytes of address space for its shadow memory, so under it the
// bound is not set (the plain build checks it).
#if defined(__SANITIZE_ADDRESS__)
constexpr const char* kAddressSpaceLimit = "";
#else
constexpr const char* kAddressSpaceLimit = "ulimit -v 262144; ";
#endif
TEST(Files, DevZeroFailsFastWithTheFileNamed) {
    Folder f;
    const char* cases[][2] = {
        {"tilt /dev/zero", "/dev/zero:1: line longer than 1048576 bytes"},
        {"fuse /dev/zero", "/dev/zero:1: line longer than 1048576 bytes"},
        {"noise /dev/zero", "/dev/zero:1: line longer than 1048576 bytes"},
        {"calibrate --method zero /dev/zero", "/dev/zero:1: line longer than 1048576 bytes"},
        {"tilt in.csv --cal /dev/zero", "/dev/zero:1: more than 4194304 bytes, the limit of a calibration file"},
        {"fuse in.csv --cal /dev/zero", "/dev/zero:1: more than 4194304 bytes, the limit of a calibration file"},
        {"calibrate --method zero in.csv --base /dev/zero",
         "/dev/zero:1: more than 4194304 bytes, the limit of a calibration file"},
        {"fuse in.csv --params /dev/zero", "/dev/zero:1: more than 4194304 bytes, the limit of a parameter file"},
        {"fuse in.csv --gyro-tempco /dev/zero",
         "/dev/zero:1: more than 4194304 bytes, the limit of a gyro temperature file"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c[0]);
        const Shell r = sh(f.dir, c[0], kAddressSpaceLimit);
        EXPECT_EQ(r.status, 2);
        EXPECT_EQ(r.err.rfind(c[1], 0), 0u) << r.err;
        EXPECT_EQ(count_lines(r.err), 1) << r.err;
    }
}

// `ulimit -f` (SIGXFSZ) and signals sent while the output is written leave no temporary.
TEST(Files, FileSizeLimitAndSignalsLeaveNoTemporaryFile) {
    Folder f;
    const auto before = f.contents();
    const Shell limited = sh(f.dir, "simulate --profile static --duration 600 -o big.csv", "ulimit -f 64; ");
    EXPECT_NE(limited.status, 0);
    EXPECT_EQ(f.contents(), before);
    for (const char* sig : {"USR1", "USR2", "ALRM", "XCPU", "VTALRM", "PIPE", "TERM"}) {
        SCOPED_TRACE(sig);
        // 1e6 s of simulation takes minutes: the signal arrives while the file is written.
        const Shell r = sh(f.dir, "simulate --profile static --duration 1000000 -o big.csv",
                           std::string("timeout -s ") + sig + " 0.3 ");
        EXPECT_NE(r.status, 0);
        EXPECT_EQ(f.contents(), before);
    }
}

TEST(Files, DemoRefusesMoreSamplesThanItsLimit) {
    Folder f;
    const Shell r = sh(f.dir, "demo --odr 1e9");
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err,
              "clino: --odr 1e+09 Hz over the demo's 120 s is 1.2e+11 samples; clino demo simulates at most 1e+07 "
              "(--odr up to 83333 Hz)\n");
    EXPECT_EQ(sh(f.dir, "demo --odr 83334").status, 2);  // 1.00001e7 samples
    EXPECT_EQ(sh(f.dir, "demo --odr 1000").status, 0);
    EXPECT_EQ(sh(f.dir, "demo --rows 0").status, 2);
}

// Every floating-point flag of every command refuses nan, inf and values beyond double.
TEST(Files, NumericFlagsAreFinite) {
    Folder f;
    const char* flags[][2] = {
        {"tilt in.csv", "--lowpass"},       {"tilt in.csv", "--odr"},
        {"tilt in.csv", "--zero-first"},    {"tilt in.csv", "--full-scale"},
        {"tilt in.csv", "--motion-g"},      {"tilt in.csv", "--motion-std-g"},
        {"fuse in.csv", "--odr"},           {"budget --sensor IIS2ICLX", "--angle"},
        {"budget --sensor IIS2ICLX", "--temp"}, {"budget --sensor IIS2ICLX", "--odr"},
        {"budget --sensor IIS2ICLX", "--factory-residual"}, {"budget --sensor IIS2ICLX", "--temp-residual"},
        {"budget --sensor IIS2ICLX", "--runtime-residual"}, {"budget", "--requirement"},
        {"demo", "--noise-density"},        {"demo", "--odr"},
        {"demo", "--offset-mg"},            {"demo", "--sensitivity-error"},
        {"noise in.csv", "--rate"},         {"noise in.csv", "--tau-min"},
        {"noise in.csv", "--tau-max"},      {"noise in.csv", "--confidence"},
        {"simulate", "--duration"},         {"calibrate --method zero in.csv", "--odr"},
    };
    for (const auto& c : flags)
        for (const char* v : {"nan", "-inf", "1e999"}) {
            const std::string args = std::string(c[0]) + " " + c[1] + "=" + v;  // "=": -inf is no option
            SCOPED_TRACE(args);
            const Shell r = sh(f.dir, args);
            EXPECT_EQ(r.status, 2);
            EXPECT_NE(r.err.find(std::string(c[1]) + ": expected a"), std::string::npos) << r.err;
            EXPECT_NE(r.err.find(std::string("'") + v + "'"), std::string::npos) << r.err;
        }
    // --band takes two numbers; each must be finite.
    EXPECT_EQ(sh(f.dir, "noise in.csv --band 1,nan").status, 2);
    EXPECT_EQ(sh(f.dir, "noise in.csv --band inf,2").status, 2);
    // Unsigned flags: "-1" is not wrapped round to the largest value.
    for (const char* args : {"demo --seed -1", "budget --sensor IIS2ICLX --monte-carlo 100 --seed -1",
                             "noise in.csv --taus -1", "noise in.csv --segment -1", "noise in.csv --threads -1"}) {
        SCOPED_TRACE(args);
        const Shell r = sh(f.dir, args);
        EXPECT_EQ(r.status, 2);
        EXPECT_NE(r.err.find("expected a non-negative integer, got '-1'"), std::string::npos) << r.err;
    }
}

// Names and fields from the user reach the terminal with their control characters escaped.
TEST(Files, MessagesShowControlCharactersEscaped) {
    Folder f;
    const std::string name = "a\x1b[31mred\x07.csv";
    const Shell missing = sh(f.dir, "tilt '" + name + "'");
    EXPECT_EQ(missing.status, 2);
    EXPECT_EQ(missing.err, "clino: cannot open 'a\\x1b[31mred\\x07.csv': No such file or directory\n");
    write_file(f.dir + "/field.csv", "time_s,acc_x_g,acc_y_g\n0,0,1\n0.01,\x1b[2J,1\n");
    const Shell field = sh(f.dir, "tilt field.csv");
    EXPECT_EQ(field.status, 2);
    EXPECT_EQ(field.err, "field.csv:3: column 'acc_x_g': '\\x1b[2J' is not a number\n");
    const Shell option = sh(f.dir, "tilt in.csv --orientation \"$(printf '\\033]0;title\\007')\"");
    EXPECT_EQ(option.status, 2);
    EXPECT_EQ(option.err.find('\x1b'), std::string::npos) << option.err;
    EXPECT_NE(option.err.find("\\x1b]0;title\\x07"), std::string::npos) << option.err;
    const Shell part = sh(f.dir, "simulate --sensor 'x\x1b[2J.json'");
    EXPECT_EQ(part.err, "clino: x\\x1b[2J.json: cannot open the sensor file\n");
}

}  // namespace
