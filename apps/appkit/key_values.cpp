#include "appkit/key_values.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "appkit/number_text.h"
#include "appkit/text.h"

namespace mixlab::apps {

KeyValue parse_key_value(const std::string& option, const std::string& cell,
                         const std::string& form) {
  const auto eq = cell.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument(fmt::format("{}: '{}' is not {}", option, cell, form));
  return {cell.substr(0, eq), cell.substr(eq + 1)};
}

KeyValues::KeyValues(std::string option, std::string text, std::vector<KeyValue> cells)
    : option_(std::move(option)), text_(std::move(text)), cells_(std::move(cells)) {}

const KeyValue* KeyValues::find(const std::string& key) const {
  const auto it =
      std::find_if(cells_.begin(), cells_.end(), [&](const KeyValue& c) { return c.key == key; });
  return it == cells_.end() ? nullptr : &*it;
}

bool KeyValues::has(const std::string& key) const {
  return find(key) != nullptr;
}

const std::string& KeyValues::text(const std::string& key) const {
  const KeyValue* c = find(key);
  if (!c)
    throw std::invalid_argument(fmt::format("{}: {} is missing in '{}'", option_, key, text_));
  return c->value;
}

std::string KeyValues::text_or(const std::string& key, const std::string& fallback) const {
  const KeyValue* c = find(key);
  return c ? c->value : fallback;
}

double KeyValues::number(const std::string& key) const {
  const std::string& value = text(key);
  const auto v = parse_finite_number(value);
  if (!v)
    throw std::invalid_argument(
        fmt::format("{}: {} is '{}', but must be a finite number", option_, key, value));
  return *v;
}

double KeyValues::number_or(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

KeyValues parse_key_values(const std::string& option, const std::string& text,
                           const std::vector<std::string>& allowed, std::string* positional) {
  std::vector<KeyValue> cells;
  const std::string in = fmt::format(" in '{}'", text);
  const std::string keys = fmt::format(" (allowed keys: {})", fmt::join(allowed, ", "));
  for (const std::string& cell : split_commas(text)) {
    if (positional && positional->empty() && !cell.empty() && cell.find('=') == std::string::npos) {
      *positional = cell;
      continue;
    }
    KeyValue kv = parse_key_value(option, cell, "KEY=VALUE" + in + keys);
    if (std::find(allowed.begin(), allowed.end(), kv.key) == allowed.end())
      throw std::invalid_argument(
          fmt::format("{}: unknown key '{}'{}{}", option, kv.key, in, keys));
    for (const KeyValue& before : cells)
      if (before.key == kv.key)
        throw std::invalid_argument(
            fmt::format("{}: key '{}' is given twice{}", option, kv.key, in));
    cells.push_back(std::move(kv));
  }
  return KeyValues(option, text, std::move(cells));
}

}  // namespace mixlab::apps
