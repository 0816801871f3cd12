#include "flag_numbers.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "clino/host/errors.hpp"

namespace clino::app {

double flag_number(const std::string& flag, const std::string& text) {
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
        throw host::UsageError(flag + ": expected a number, got '" + text + "'");
    return v;
}

CLI::Validator finite_number() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            errno = 0;
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
                return "expected a finite number, got '" + text + "'";
            return {};
        },
        "NUMBER");
}

CLI::Validator non_negative_integer() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            const bool digits = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
            return digits ? std::string() : "expected a non-negative integer, got '" + text + "'";
        },
        "N");
}

long flag_integer(const std::string& flag, const std::string& text) {
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
        throw host::UsageError(flag + ": expected an integer, got '" + text + "'");
    return v;
}

std::uint64_t flag_unsigned(const std::string& flag, const std::string& text) {
    // strtoull accepts "-1" and wraps it round; a seed of 18446744073709551615 is not what
    // anyone typing -1 meant.
    const std::string message = flag + ": expected a non-negative integer, got '" + text + "'";
    if (text.empty() || text[0] == '-') throw host::UsageError(message);
    errno = 0;
    char* end = nullptr;
    const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
    if (end != text.c_str() + text.size() || errno == ERANGE) throw host::UsageError(message);
    return v;
}

}  // namespace clino::app
