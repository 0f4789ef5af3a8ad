#pragma once
/// @file config.hpp  YAML configuration with file:line diagnostics (no Simbody, no yaml-cpp
/// in this header). Model files have no defaults; trial settings do (DESIGN 10b).
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace salamander {

/// The one error type of the config layer. what() is "FILE:LINE: message".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& message() const { return message_; }
  /// The error as a user reads it: "FILE:LINE: message", or "SOURCE: message" when the source
  /// is a command-line argument (line 0, e.g. "--set 'trial.seed=x'") or a whole file.
  std::string Report() const;

 private:
  std::string file_;
  int line_;
  std::string message_;
};

/// The allowed values of a numeric config key. Every numeric key of the trial and model files
/// is declared once, with its range, in a key table (TrialNumericKeys(), ModelNumericKeys()),
/// and every read of the key checks it.
struct NumberRange {
  double min = 0;
  double max = 0;
  bool min_exclusive = false;  ///< (min, max]: e.g. a positive length
  bool integer = false;        ///< a whole number, read exactly (no rounding)
  bool Contains(double v) const { return (min_exclusive ? v > min : v >= min) && v <= max; }
  /// "a number > 0 and <= 1e+06", "an integer from 1 to 1e+09".
  std::string Describe() const;
};

/// A declared numeric key: its dotted path ("trial.duration_s"; list elements as
/// "body.segments[].mass_g"), unit and range.
struct NumericKey {
  std::string path;
  std::string unit;
  NumberRange range;
};

/// The largest config file (and text) the loader accepts, in bytes (1 MiB). Our files are a
/// few kB; the limit keeps a huge file from exhausting memory in the YAML parser.
inline constexpr size_t kMaxConfigBytes = 1u << 20;

/// A node of a loaded YAML document. Cheap to copy (shares the document).
/// Keys are addressed by their dotted path from the document root ("body.segments").
class ConfigNode {
 public:
  ConfigNode();
  ~ConfigNode();
  ConfigNode(const ConfigNode&);
  ConfigNode& operator=(const ConfigNode&);

  /// Loads a file. Rejects what is not a readable regular file (naming what it is, or the
  /// errno text), files over kMaxConfigBytes, empty files (no keys), syntax errors,
  /// anchors/aliases, duplicate keys and non-finite numbers. @throws ConfigError naming the
  /// file and line.
  static ConfigNode LoadFile(const std::string& path);
  /// Loads text; `source` names it in messages. Empty text is an empty map.
  static ConfigNode LoadString(const std::string& text, const std::string& source);

  bool IsMap() const;
  bool IsSequence() const;
  bool IsScalar() const;
  bool IsNull() const;

  /// True if this map has `key`.
  bool Has(const std::string& key) const;
  /// The child `key` of this map. @throws ConfigError "missing key 'a.b'" at this node's line.
  ConfigNode operator[](const std::string& key) const;
  /// Element i of a sequence.
  ConfigNode at(size_t i) const;
  /// Number of elements (sequence) or keys (map).
  size_t size() const;
  /// The keys of a map, in file order.
  std::vector<std::string> Keys() const;

  double AsDouble() const;    ///< finite number, else ConfigError
  double AsDouble(double min, double max) const;  ///< and inside [min, max]
  int64_t AsInt() const;
  /// A number inside `range` (an integer range reads the text exactly, as AsInt()).
  /// @throws ConfigError naming the key, the value found and the range expected.
  double AsNumber(const NumberRange& range, const std::string& unit = "") const;
  /// An unsigned 64-bit integer: decimal digits only, 0 to 18446744073709551615.
  uint64_t AsUint64() const;
  bool AsBool() const;
  std::string AsString() const;
  std::vector<double> AsDoubles() const;  ///< a sequence of finite numbers

  /// Optional keys of trial settings: the value, or `fallback` — which is then written into
  /// the document so that Dump() shows the resolved config.
  double GetDouble(const std::string& key, double fallback) const;
  int64_t GetInt(const std::string& key, int64_t fallback) const;
  bool GetBool(const std::string& key, bool fallback) const;
  std::string GetString(const std::string& key, const std::string& fallback) const;

  /// @throws ConfigError for the first key of this map not in `allowed` (the message lists them).
  void CheckKeys(const std::vector<std::string>& allowed) const;
  /// @throws ConfigError with this node's location and `message`.
  [[noreturn]] void Fail(const std::string& message) const;

  const std::string& file() const;
  /// True when the document was read by LoadFile (file() is then the path it was read from);
  /// false for text given in memory (LoadString).
  bool from_file() const;
  int line() const;          ///< 1-based; 0 for a value set from the command line (Set)
  const std::string& path() const;  ///< dotted key path from the root ("" for the root)
  /// Location prefix "FILE:LINE".
  std::string where() const;
  /// The scalar text as written (for scalars).
  std::string Text() const;

  /// YAML text of this node (and children).
  std::string Dump() const;

  /// Sets `dotted_key` (relative to this node) to the YAML value `value_text`, creating maps on
  /// the way; messages for it name `source` (e.g. "--set 'trial.seed=3'", line 0).
  /// @throws ConfigError.
  void Set(const std::string& dotted_key, const std::string& value_text,
           const std::string& source);

  struct Impl;

 private:
  explicit ConfigNode(std::shared_ptr<Impl> impl);
  std::shared_ptr<Impl> impl_;
};

/// Splits "a.b.c=value" of a --set flag. @throws ConfigError(source, 0, ...) when malformed.
std::pair<std::string, std::string> ParseSetArgument(const std::string& arg,
                                                     const std::string& source = "--set");

/// The names of `known` closest to `given` (a user's misspelling): edit distance, case
/// ignored, at most max(1, |given| / 3) and less than |given|; the nearest first, at most `max`.
/// One helper for every name a user types: options, config keys, plugin parameters, trial and
/// integrator names.
std::vector<std::string> ClosestNames(const std::string& given, const std::vector<std::string>& known,
                                      size_t max = 3);
/// " (did you mean 'a'?)", " (did you mean 'a' or 'b'?)", ... or "" when nothing is close.
std::string DidYouMean(const std::string& given, const std::vector<std::string>& known);

/// FNV-1a 64-bit hash of text, as 16 hex digits (config identity in trial records).
std::string HashText(const std::string& text);

}  // namespace salamander
