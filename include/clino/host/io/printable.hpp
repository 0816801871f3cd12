// Text from files and the command line (file names, CSV fields, JSON strings) made safe to
// print on a terminal: a message must not move the cursor, change colours or split lines.
#pragma once

#include <string>
#include <string_view>

namespace clino::host {

// `text` with every control character escaped as \xNN: the C0 controls (0x00-0x1f, newline
// and tab included), DEL (0x7f), the C1 controls U+0080-U+009F, and every byte that is not
// part of valid UTF-8 (a lone 0x9b is CSI to some terminals). Other UTF-8 stays as it is.
std::string printable(std::string_view text);

}  // namespace clino::host
