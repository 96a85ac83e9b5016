#pragma once
// The run summary (--summary FILE.json): one JSON object, keys in insertion order. Components add
// their keys in Component::summarize().

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace wbc {

class Summary {
 public:
  void set(const std::string& key, double value);
  void set(const std::string& key, int value) { set(key, static_cast<long long>(value)); }
  void set(const std::string& key, long long value);
  void set(const std::string& key, bool value);
  void set(const std::string& key, const std::string& value);
  void set(const std::string& key, const char* value) { set(key, std::string(value)); }
  void set(const std::string& key, const std::vector<double>& value);
  void set(const std::string& key, const std::vector<std::pair<std::string, double>>& object);
  void set(const std::string& key, const std::optional<double>& value_or_null);
  void set_json(const std::string& key, std::string raw_json);  // caller guarantees valid JSON

  bool has(const std::string& key) const;
  const std::string* raw(const std::string& key) const;  // the JSON text of a key, or null
  std::string to_json() const;                            // pretty-printed, ends with '\n'
  // Every key with its JSON text, in insertion order.
  const std::vector<std::pair<std::string, std::string>>& entries() const { return entries_; }

  static std::string number(double v);  // shortest round-trip form; NaN/inf become null
  static std::string quote(const std::string& s);

 private:
  std::vector<std::pair<std::string, std::string>> entries_;
};

}  // namespace wbc
