// A whole small text file (a JSON calibration, parameter or part file) read with a size limit,
// so that a wrong name (/dev/zero, a log, a FIFO that never ends) fails at once with the file
// named instead of filling memory.
#pragma once

#include <cstddef>
#include <string>

namespace clino::host {

// The largest JSON file any command reads, 4 MiB (the largest shipped one is a few kB).
inline constexpr std::size_t kMaxJsonFileBytes = std::size_t{4} << 20;

// The file's bytes; "-" is standard input. `what` names the kind of file in messages
// ("calibration file"). Throws InputError "PATH: cannot open the WHAT", or
// "PATH:LINE: more than N bytes, the limit of a WHAT" (LINE where the limit is reached).
std::string read_text_file(const std::string& path, const std::string& what,
                           std::size_t max_bytes = kMaxJsonFileBytes);

}  // namespace clino::host
