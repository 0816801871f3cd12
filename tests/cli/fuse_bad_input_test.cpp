// Bad input to `clino fuse`: one line on standard error, exit status 2, nothing on standard
// output, no output file (and no temporary one) left behind, an existing output file and the
// input never touched. (Its happy paths are in fuse_golden_test.cpp and tests/fusion.)
#include <gtest/gtest.h>

#include <regex>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace {

using namespace clino_cli_test;

// A device lying flat, at rest: `rows` rows at 100 Hz; `bad_row` (1-based data row, 0: none)
// holds text where acc_y belongs.
std::string imu_csv(int rows, int bad_row = 0) {
    std::string s = "time_s,acc_x_g,acc_y_g,acc_z_g,gyr_x_dps,gyr_y_dps,gyr_z_dps\n";
    for (int k = 1; k <= rows; ++k)
        s += std::to_string(k) + "e-2,0.01," + (k == bad_row ? "abc" : "-0.02") + ",0.9997,0.1,-0.1,0.05\n";
    return s;
}

// A scratch folder with an input file (and whatever a test adds), removed with everything in it.
struct Scratch {
    std::string dir = temp_dir();
    std::string input = dir + "/imu.csv";
    explicit Scratch(const std::string& text = imu_csv(50)) { write_file(input, text); }
    std::string add(const std::string& name, const std::string& text) const {
        write_file(dir + "/" + name, text);
        return dir + "/" + name;
    }
    std::vector<std::string> files() const { return list_dir(dir); }
    ~Scratch() {
        for (const std::string& n : list_dir(dir)) ::unlink((dir + "/" + n).c_str());
        ::rmdir(dir.c_str());
    }
};

void expect_one_line_error(const Result& r) {
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out.substr(0, 200);
}

struct Case {
    std::string args;     // after "fuse"; {in} is replaced by the input path, {dir} by the folder
    std::string message;  // a regular expression for the whole of standard error
};

// Replaces every `placeholder` in `s` by `value`.
std::string replace_all(std::string s, const std::string& placeholder, const std::string& value) {
    for (auto at = s.find(placeholder); at != std::string::npos; at = s.find(placeholder, at + value.size()))
        s.replace(at, placeholder.size(), value);
    return s;
}

std::string expand(const std::string& s, const Scratch& sc) {
    return replace_all(replace_all(s, "{in}", "'" + sc.input + "'"), "{dir}", sc.dir);
}

// Every case runs with -o into the scratch folder: afterwards the folder holds exactly what it
// held before, and the input is unchanged.
void run_cases(const Scratch& sc, const std::vector<Case>& cases) {
    const std::vector<std::string> before = sc.files();
    const std::string input_before = read_file(sc.input);
    for (const Case& c : cases) {
        const std::string args = "fuse " + expand(c.args, sc) + " -o '" + sc.dir + "/attitude.csv'";
        SCOPED_TRACE(args);
        const Result r = run(args);
        expect_one_line_error(r);
        EXPECT_TRUE(std::regex_match(r.err, std::regex(c.message))) << r.err;
        EXPECT_EQ(sc.files(), before);
        EXPECT_EQ(read_file(sc.input), input_before);
    }
}

TEST(BadInputFuse, MissingGyroColumnsAreNamed) {
    Scratch sc("time_s,acc_x_g,acc_y_g,acc_z_g\n0,0,0,1\n0.01,0,0,1\n");
    run_cases(sc, {{"{in}", "clino: .*imu.csv: no angular rate column gyr_x_\\* \\(suffix one of rads, dps, mdps\\); "
                          "name it with --gyr-cols\n"}});
    Scratch two("time_s,acc_x_g,acc_y_g,acc_z_g,gyr_x_rads,gyr_y_rads\n0,0,0,1,0,0\n");
    run_cases(two, {{"{in}", "clino: .*imu.csv: no angular rate column gyr_z_\\* .*\n"},
                    {"{in} --gyr-cols gyr_x_rads,gyr_y_rads,wz", "clino: .*no column 'wz' \\(named by --gyr-cols\\).*\n"}});
}

TEST(BadInputFuse, CommandLineErrors) {
    Scratch sc;
    run_cases(sc, {
                      {"", "clino: input is required \\(see --help\\)\n"},
                      {"{in} --bogus", "clino: The following argument was not expected: --bogus \\(see --help\\)\n"},
                      {"{in} other.csv", "clino: The following argument was not expected: other.csv \\(see --help\\)\n"},
                      {"{in} --set gate_sigma", "clino: 'gate_sigma': expected NAME=VALUE\n"},
                      {"{in} --set gate_sigma=abc", "clino: 'gate_sigma=abc': the value is not a number\n"},
                      {"{in} --set no_such_parameter=1", "clino: unknown fusion parameter 'no_such_parameter'; known: .*\n"},
                      {"{in} --gyr-unit furlong", "clino: unknown angular rate unit 'furlong' \\(use one of: rads, dps, mdps\\)\n"},
                      {"{in} --odr -5", "clino: --odr takes a positive rate in Hz\n"},
                      {"{in} --float --offline", "clino: --float runs the online filter; --offline computes in double\n"},
                      {"{in} --offline --save-gyro-tempco {dir}/gyro.json",
                       "clino: --save-gyro-tempco saves what the online filter learned: not with --offline\n"},
                  });
}

TEST(BadInputFuse, ParameterFileWithAnUnknownKeyOrAValueOutOfRange) {
    Scratch sc;
    const std::string unknown = sc.add("unknown.json", "{\"gate_sigma\": 3, \"gyro_noise\": 0.01}\n");
    const std::string saturation = sc.add("saturation.json", "{\"saturation_fraction\": 1.5}\n");
    const std::string gate = sc.add("gate.json", "{\"gate_sigma\": 0}\n");
    const std::string negative = sc.add("negative.json", "{\"max_gap_s\": -0.25}\n");
    const std::string bias = sc.add("bias.json", "{\"gyro_bias_sigma_init_dps\": 2, \"gyro_bias_sigma_max_dps\": 1}\n");
    const std::string text = sc.add("text.json", "{\"gate_sigma\": \"four\"}\n");
    const std::string array = sc.add("array.json", "[4]\n");
    const std::string broken = sc.add("broken.json", "{\"gate_sigma\": \n");
    run_cases(sc, {
                      {"{in} --params " + unknown, "clino: unknown fusion parameter 'gyro_noise'; known: gyro_noise_density_dps_per_rthz, .*\n"},
                      {"{in} --params " + saturation, "clino: fusion parameter saturation_fraction = 1.5: saturation fraction must lie in \\[0.5, 1\\]\n"},
                      {"{in} --params " + gate, "clino: fusion parameter gate_sigma = 0: noise densities, sigmas, time constants, the gate and the gap must be positive \\(range 1 to 1000 sigma\\)\n"},
                      {"{in} --params " + negative, "clino: fusion parameter max_gap_s = -0.25: fusion parameters must be finite non-negative numbers \\(range 0.0001 to 10000 s\\)\n"},
                      {"{in} --params " + bias, "clino: fusion parameters: gyro_bias_sigma_max must be at least gyro_bias_sigma_init\n"},
                      {"{in} --set saturation_fraction=0", "clino: fusion parameter saturation_fraction = 0: saturation fraction must lie in \\[0.5, 1\\]\n"},
                      {"{in} --params " + text, "clino: .*text.json: parameter 'gate_sigma' is not a number\n"},
                      {"{in} --params " + array, "clino: .*array.json: expected a JSON object .*\n"},
                      {"{in} --params " + broken, "clino: .*broken.json: not JSON .*\n"},
                      {"{in} --params {dir}/none.json", "clino: .*none.json: cannot open the parameter file\n"},
                  });
}

TEST(BadInputFuse, MissingFilesAreNamed) {
    Scratch sc;
    run_cases(sc, {
                      {"/nonexistent/imu.csv", "clino: cannot open '/nonexistent/imu.csv': No such file or directory\n"},
                      {"{in} --cal {dir}/none.cal.json", "clino: .*none.cal.json: cannot open the calibration file\n"},
                      {"{in} --gyro-tempco {dir}/none.json", "clino: .*none.json: cannot open the gyro temperature file\n"},
                  });
}

TEST(BadInputFuse, FileLevelProblems) {
    Scratch empty("");
    run_cases(empty, {{"{in}", "clino: .*imu.csv: empty file \\(no header row\\)\n"}});
    Scratch header("time_s,acc_x_g,acc_y_g,acc_z_g,gyr_x_dps,gyr_y_dps,gyr_z_dps\n");
    run_cases(header, {{"{in}", "clino: .*imu.csv: no data rows after the header\n"}});
    Scratch two_axis("time_s,acc_x_g,acc_y_g,gyr_x_dps,gyr_y_dps,gyr_z_dps\n0,0,0,0,0,0\n");
    run_cases(two_axis, {{"{in}", "clino: .*imu.csv: the dynamic inclinometer needs three accelerometer axes.*\n"}});
    Scratch no_time("acc_x_g,acc_y_g,acc_z_g,gyr_x_dps,gyr_y_dps,gyr_z_dps\n0,0,1,0,0,0\n");
    run_cases(no_time, {{"{in}", "clino: .*imu.csv has no time column .*: give the sample rate with --odr HZ\n"}});
}

TEST(BadInputFuse, OutputNamingTheInputIsRefusedInEverySpelling) {
    Scratch sc;
    const std::string before = read_file(sc.input);
    ASSERT_EQ(::symlink(sc.input.c_str(), (sc.dir + "/link.csv").c_str()), 0);
    ASSERT_EQ(::link(sc.input.c_str(), (sc.dir + "/hard.csv").c_str()), 0);
    for (const std::string& o : {sc.input, sc.dir + "/./imu.csv", sc.dir + "/link.csv", sc.dir + "/hard.csv"}) {
        for (const char* mode : {"", " --offline", " --float"}) {
            SCOPED_TRACE(o + mode);
            const Result r = run("fuse '" + sc.input + "' -o '" + o + "'" + mode);
            expect_one_line_error(r);
            EXPECT_NE(r.err.find("is the input file; write to another file"), std::string::npos) << r.err;
            EXPECT_EQ(read_file(sc.input), before);
        }
    }
    // Standard input redirected from the output file.
    const Result r = run("fuse - -o '" + sc.input + "' < '" + sc.input + "'");
    expect_one_line_error(r);
    EXPECT_EQ(read_file(sc.input), before);
    EXPECT_EQ(sc.files().size(), 3u);
}

// A malformed row after the first 4096 (the rows read ahead before any output is written): the
// rows before it are on their way to the temporary file, which is removed; an existing output
// file stays as it was.
TEST(BadInputFuse, AMalformedRowLateInTheFileLeavesNoPartialOutput) {
    Scratch sc(imu_csv(9000, 8000));
    const std::string out = sc.add("attitude.csv", "earlier results\n");
    for (const char* mode : {"", " --offline", " --float"}) {
        SCOPED_TRACE(mode);
        const Result r = run("fuse '" + sc.input + "' -o '" + out + "'" + mode);
        expect_one_line_error(r);
        EXPECT_EQ(r.err, sc.input + ":8001: column 'acc_y_g': 'abc' is not a number\n");
        EXPECT_EQ(read_file(out), "earlier results\n");
        EXPECT_EQ(sc.files().size(), 2u);  // imu.csv, attitude.csv: no temporary file
    }
    // Without -o the rows before the bad one are streamed (as documented), then the error.
    const Result r = run("fuse '" + sc.input + "'");
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
}

}  // namespace
