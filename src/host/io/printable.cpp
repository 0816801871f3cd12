#include "clino/host/io/printable.hpp"

#include <cstdio>

namespace clino::host {

namespace {

void escape(std::string& out, unsigned char c) {
    char buf[5];
    std::snprintf(buf, sizeof buf, "\\x%02x", c);
    out += buf;
}

// The length of the valid UTF-8 sequence of two or more bytes at p (RFC 3629: no overlong
// forms, no surrogates, at most U+10FFFF), or 0.
std::size_t utf8_length(const unsigned char* p, std::size_t n) {
    auto cont = [&](std::size_t i) { return i < n && (p[i] & 0xC0) == 0x80; };
    const unsigned char c = p[0];
    if (c >= 0xC2 && c <= 0xDF) return cont(1) ? 2 : 0;
    if (c >= 0xE0 && c <= 0xEF) {
        if (!cont(1) || !cont(2)) return 0;
        if (c == 0xE0 && p[1] < 0xA0) return 0;  // overlong
        if (c == 0xED && p[1] >= 0xA0) return 0;  // a surrogate
        return 3;
    }
    if (c >= 0xF0 && c <= 0xF4) {
        if (!cont(1) || !cont(2) || !cont(3)) return 0;
        if (c == 0xF0 && p[1] < 0x90) return 0;  // overlong
        if (c == 0xF4 && p[1] >= 0x90) return 0;  // beyond U+10FFFF
        return 4;
    }
    return 0;
}

}  // namespace

std::string printable(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    const auto* p = reinterpret_cast<const unsigned char*>(text.data());
    const std::size_t n = text.size();
    for (std::size_t i = 0; i < n;) {
        const unsigned char c = p[i];
        if (c < 0x80) {
            if (c < 0x20 || c == 0x7F) escape(out, c);
            else out += static_cast<char>(c);
            ++i;
            continue;
        }
        const std::size_t len = utf8_length(p + i, n - i);
        if (len == 0) {
            escape(out, c);
            ++i;
        } else if (len == 2 && c == 0xC2 && p[i + 1] < 0xA0) {  // U+0080..U+009F, the C1 controls
            escape(out, c);
            escape(out, p[i + 1]);
            i += 2;
        } else {
            out.append(text.data() + i, len);
            i += len;
        }
    }
    return out;
}

}  // namespace clino::host
