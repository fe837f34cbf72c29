// Text from a user's file, made safe to print in an error message: a message that echoes a
// case's run name or a word of an STL file must not write raw control bytes (a newline, a NUL,
// an escape sequence) or a binary file's bytes to the terminal. And a duration as hh:mm:ss for
// progress lines. Host-only, header-only.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

namespace plunge {

// `s` with every byte outside printable ASCII written as \n, \t, \r or \xHH, cut at about
// `max_chars` characters with "..." after it (the byte count says how long it was).
inline std::string printable(const std::string& s, std::size_t max_chars = 40) {
  std::string out;
  std::size_t n = 0;
  for (; n < s.size() && out.size() < max_chars; ++n) {
    const unsigned char c = static_cast<unsigned char>(s[n]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\\') {
      out += "\\\\";
    } else if (c < 0x20 || c >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (n < s.size()) out += "... (" + std::to_string(s.size()) + " bytes)";
  return out;
}

// A duration as hh:mm:ss (the run's and the sweep's ETA), "--:--:--" when unknown or negative.
inline std::string hms(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--:--";
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  return buf;
}

}  // namespace plunge
