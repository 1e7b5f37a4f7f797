// Error messages as one printable line (rotation.hpp): the contract of every quatvk::Error.
#include <quatvk/job.hpp>
#include <quatvk/rotation.hpp>

#include <string>
#include <string_view>

namespace quatvk {

// A message as one printable line: bytes that are not printable UTF-8 (control characters, stray
// or overlong bytes from a hostile file) become \xNN, line breaks spaces, and a message longer
// than 400 characters is cut (at a character boundary) with "...".
std::string printable_line(std::string_view text) {
    std::string out;
    const auto* s = reinterpret_cast<const unsigned char*>(text.data());
    const std::size_t n = text.size();
    auto hex = [&out](unsigned char c) {
        static const char digits[] = "0123456789abcdef";
        out += "\\x";
        out += digits[c >> 4];
        out += digits[c & 15];
    };
    for (std::size_t i = 0; i < n && out.size() < 400;) {
        const unsigned char c = s[i];
        if (c == '\n' || c == '\r' || c == '\t') {
            out += ' ';
            ++i;
        } else if (c < 0x20 || c == 0x7f) {
            hex(c);
            ++i;
        } else if (c < 0x80) {
            out += char(c);
            ++i;
        } else {
            // A well-formed UTF-8 sequence of a code point from U+00A0 (no C1 controls), no surrogates.
            const std::size_t len = c >= 0xf0 && c <= 0xf4 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 && c <= 0xdf ? 2 : 0;
            bool ok = len > 0 && i + len <= n;
            std::uint32_t cp = len == 2 ? c & 0x1f : len == 3 ? c & 0x0f : c & 0x07;
            for (std::size_t k = 1; ok && k < len; ++k) {
                ok = (s[i + k] & 0xc0) == 0x80;
                cp = (cp << 6) | (s[i + k] & 0x3f);
            }
            ok = ok && cp >= 0xa0 && !(cp >= 0xd800 && cp <= 0xdfff) && cp <= 0x10ffff &&
                 !(len == 3 && cp < 0x800) && !(len == 4 && cp < 0x10000);
            if (ok) {
                out.append(text, i, len);
                i += len;
            } else {
                hex(c);
                ++i;
            }
        }
        if (i < n && out.size() >= 400) out += "...";
    }
    return out;
}

void JobResult::throw_if_failed() const {
    if (!ok) throw InvalidInput(message);
}

}  // namespace quatvk
