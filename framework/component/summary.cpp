#include "wbc/summary.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace wbc {

std::string Summary::number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// The length of the valid UTF-8 sequence at s[i] (1-4), or 0 when the bytes there are not one.
static size_t utf8_length(const std::string& s, size_t i) {
  const unsigned char c = static_cast<unsigned char>(s[i]);
  size_t n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return 0;
  if (n == 2 && c < 0xC2) return 0;  // overlong
  return n;
}

std::string Summary::quote(const std::string& s) {
  // JSON is UTF-8: a byte that is not part of valid UTF-8 (a Latin-1 path, say) is written as the
  // JSON escape of the code point U+00XX of that byte, so the summary stays valid JSON.
  std::string o = "\"";
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const size_t n = utf8_length(s, i);
    if (n > 1) {
      o.append(s, i, n);
      i += n;
      continue;
    }
    ++i;
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      case '\r': o += "\\r"; break;
      default:
        if (c < 0x20 || n == 0) {
          char b[8];
          std::snprintf(b, sizeof b, "\\u%04x", c);
          o += b;
        } else {
          o += static_cast<char>(c);
        }
    }
  }
  return o + "\"";
}

void Summary::set_json(const std::string& key, std::string raw) {
  for (auto& e : entries_)
    if (e.first == key) {
      e.second = std::move(raw);
      return;
    }
  entries_.emplace_back(key, std::move(raw));
}

void Summary::set(const std::string& key, double v) { set_json(key, number(v)); }
void Summary::set(const std::string& key, long long v) { set_json(key, std::to_string(v)); }
void Summary::set(const std::string& key, bool v) { set_json(key, v ? "true" : "false"); }
void Summary::set(const std::string& key, const std::string& v) { set_json(key, quote(v)); }
void Summary::set(const std::string& key, const std::optional<double>& v) {
  set_json(key, v ? number(*v) : "null");
}
void Summary::set(const std::string& key, const std::vector<double>& v) {
  std::string o = "[";
  for (size_t i = 0; i < v.size(); ++i) o += (i ? ", " : "") + number(v[i]);
  set_json(key, o + "]");
}
void Summary::set(const std::string& key,
                  const std::vector<std::pair<std::string, double>>& object) {
  std::string o = "{";
  for (size_t i = 0; i < object.size(); ++i)
    o += (i ? ", " : "") + quote(object[i].first) + ": " + number(object[i].second);
  set_json(key, o + "}");
}

bool Summary::has(const std::string& key) const { return raw(key) != nullptr; }

const std::string* Summary::raw(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.first == key) return &e.second;
  return nullptr;
}

std::string Summary::to_json() const {
  std::string o = "{\n";
  for (size_t i = 0; i < entries_.size(); ++i)
    o += "  " + quote(entries_[i].first) + ": " + entries_[i].second +
         (i + 1 < entries_.size() ? ",\n" : "\n");
  return o + "}\n";
}

}  // namespace wbc
