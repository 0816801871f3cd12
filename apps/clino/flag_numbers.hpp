// Numeric flags read as text and converted by the command (clino simulate, clino calibrate),
// or parsed by CLI11 and checked with finite_number() (the other commands): a bad value is a
// one-line usage error with exit status 2, like every other error. No flag takes nan or inf.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace clino::app {

// A finite number; throws UsageError "FLAG: expected a number, got 'TEXT'".
double flag_number(const std::string& flag, const std::string& text);

// The check of every floating-point option CLI11 parses: the text must be a number
// flag_number() accepts (finite: no nan, no inf, nothing beyond double's range).
CLI::Validator finite_number();

// The check of every unsigned option CLI11 parses (a seed, a count): CLI11 would take "-1"
// and wrap it round to the largest value.
CLI::Validator non_negative_integer();

// A decimal integer; throws UsageError "FLAG: expected an integer, got 'TEXT'".
long flag_integer(const std::string& flag, const std::string& text);

// A non-negative decimal integer (a seed); throws UsageError
// "FLAG: expected a non-negative integer, got 'TEXT'".
std::uint64_t flag_unsigned(const std::string& flag, const std::string& text);

}  // namespace clino::app
