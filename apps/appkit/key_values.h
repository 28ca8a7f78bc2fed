#pragma once
// KEY=VALUE text typed on the command line: one pair (--mixture LABEL=SPECIMEN) or a comma list of
// them (--force-pdf a=2.03,b=64,c=24,d=49; --specimen synthetic:gradation=FILE,pixel_mm=2). Every
// command reads such text through these functions, so every one refuses the same mistakes in the
// same words: a cell without '=', an empty key, a key outside the allowed names (listed in the
// message) and a key given twice, each as one std::invalid_argument that starts with the option.
// Values stay text until a caller asks for a number, which must then be one finite double
// (parse_finite_number, appkit/number_text.h).
#include <string>
#include <vector>

namespace mixlab::apps {

struct KeyValue {
  std::string key;
  std::string value;
};

/// "KEY=VALUE" -> {KEY, VALUE}, split at the first '=' (the value may hold more); the value may
/// be empty. std::invalid_argument "OPTION: 'CELL' is not FORM" without '=' or with nothing before
/// it; `form` says what was expected, e.g. "LABEL=SPECIMEN".
KeyValue parse_key_value(const std::string& option, const std::string& cell,
                         const std::string& form = "KEY=VALUE");

/// The pairs of one KEY=VALUE list, in the order given, each key once; looked up by key.
class KeyValues {
 public:
  /// `option` and `text` are what the messages quote; `cells` have distinct keys.
  KeyValues(std::string option, std::string text, std::vector<KeyValue> cells);

  /// The pairs in the order they were typed.
  const std::vector<KeyValue>& cells() const { return cells_; }
  bool has(const std::string& key) const;
  /// The value of `key`; std::invalid_argument "OPTION: KEY is missing in 'TEXT'" without it.
  const std::string& text(const std::string& key) const;
  /// The value of `key`, or `fallback` without it.
  std::string text_or(const std::string& key, const std::string& fallback) const;
  /// The value of `key` as one finite number; std::invalid_argument "OPTION: KEY is 'V', but must
  /// be a finite number" otherwise, or the missing-key error of text().
  double number(const std::string& key) const;
  /// number(key), or `fallback` without the key.
  double number_or(const std::string& key, double fallback) const;

 private:
  const KeyValue* find(const std::string& key) const;
  std::string option_;
  std::string text_;
  std::vector<KeyValue> cells_;
};

/// "k1=v1,k2=v2,..." (cells split at every comma, appkit/text.h split_commas) -> KeyValues whose
/// keys are all in `allowed`. std::invalid_argument starting with "OPTION: " for a cell that is
/// not KEY=VALUE (an empty text or a trailing comma gives an empty cell), an unknown key (the
/// message lists `allowed`) or a key given twice. With `positional`, one cell without '=' is
/// allowed (image:FILE,pixel_mm=P) and stored there; a second one is refused as not KEY=VALUE.
KeyValues parse_key_values(const std::string& option, const std::string& text,
                           const std::vector<std::string>& allowed,
                           std::string* positional = nullptr);

}  // namespace mixlab::apps
