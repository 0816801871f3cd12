// read_text_file: the whole file up to its limit; beyond it, FILE:LINE without reading on.
#include <gtest/gtest.h>

#include <string>

#include "clino/host/errors.hpp"
#include "clino/host/io/text_file.hpp"
#include "host_test_support.hpp"

namespace {

using clino::host::InputError;
using clino::host::read_text_file;
using clino_host_test::TempFile;

std::string message_of(const std::string& path, std::size_t limit) {
    try {
        read_text_file(path, "calibration file", limit);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(TextFile, UpToTheLimitIsRead) {
    TempFile f("{\n \"a\": 1\n}\n", "c.json");
    EXPECT_EQ(read_text_file(f.path, "calibration file", 12), "{\n \"a\": 1\n}\n");  // 12 bytes
}

TEST(TextFile, BeyondTheLimitIsRefusedWithFileAndLine) {
    TempFile f("{\n \"a\": 1\n}\n", "c.json");  // 12 bytes, the 12th on line 3
    EXPECT_EQ(message_of(f.path, 11), f.path + ":3: more than 11 bytes, the limit of a calibration file");
    EXPECT_EQ(message_of(f.path, 2), f.path + ":2: more than 2 bytes, the limit of a calibration file");
}

TEST(TextFile, AnEndlessDeviceStopsAtTheLimit) {
    EXPECT_EQ(message_of("/dev/zero", clino::host::kMaxJsonFileBytes),
              "/dev/zero:1: more than 4194304 bytes, the limit of a calibration file");
    EXPECT_EQ(message_of("/no/such.json", 10), "/no/such.json: cannot open the calibration file");
}

}  // namespace
