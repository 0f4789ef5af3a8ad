// Unit tests of the config layer (salamander/config.hpp): ConfigNode loading, lookup, typed
// access with "FILE:LINE: message" diagnostics, defaults written back, --set overrides,
// ParseSetArgument and HashText. No Simbody.
#include "config_catch.hpp"
#include "salamander/config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace {

using salamander::ConfigError;
using salamander::ConfigNode;
using salamander::HashText;
using salamander::ParseSetArgument;

// Runs f, which must throw ConfigError; returns it.
ConfigError Catch(const std::function<void()>& f) { return salamander::testing_util::CatchConfigError(f); }

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

const char* kDoc =
    "a: 1.5\n"          // 1
    "b:\n"              // 2
    "  c: 2\n"          // 3
    "  d: text\n"       // 4
    "list:\n"           // 5
    "  - {n: 1, m: 2}\n"  // 6
    "  - 3\n"           // 7
    "flag: true\n";     // 8

TEST(ConfigNode, LoadStringAndHas) {
  ConfigNode r = ConfigNode::LoadString(kDoc, "mem.yaml");
  EXPECT_TRUE(r.IsMap());
  EXPECT_EQ(r.file(), "mem.yaml");
  EXPECT_TRUE(r.Has("a"));
  EXPECT_TRUE(r.Has("b"));
  EXPECT_FALSE(r.Has("c"));  // only at b.c
  EXPECT_FALSE(r.Has("zz"));
  EXPECT_TRUE(r["b"].Has("c"));
  EXPECT_DOUBLE_EQ(r["a"].AsDouble(), 1.5);
  EXPECT_DOUBLE_EQ(r["b"]["c"].AsDouble(), 2.0);
  EXPECT_EQ(r["b"]["c"].AsInt(), 2);
  EXPECT_EQ(r["b"]["d"].AsString(), "text");
  EXPECT_TRUE(r["flag"].AsBool());
  EXPECT_EQ(r["b"]["c"].path(), "b.c");
  EXPECT_EQ(r["b"]["d"].line(), 4);
  EXPECT_EQ(r["b"]["d"].where(), "mem.yaml:4");
  ASSERT_TRUE(r["list"].IsSequence());
  EXPECT_EQ(r["list"].size(), 2u);
  EXPECT_EQ(r["list"].at(0)["m"].line(), 6);
  EXPECT_EQ(r["list"].at(0)["m"].path(), "list[0].m");
  EXPECT_DOUBLE_EQ(r["list"].at(1).AsDouble(), 3.0);
  EXPECT_EQ(r.Keys(), (std::vector<std::string>{"a", "b", "list", "flag"}));
  // An empty document is an empty map.
  ConfigNode e = ConfigNode::LoadString("", "empty");
  EXPECT_TRUE(e.IsMap());
  EXPECT_EQ(e.size(), 0u);
}

TEST(ConfigNode, MissingKeyMessageHasLine) {
  ConfigNode r = ConfigNode::LoadString(kDoc, "mem.yaml");
  ConfigError e = Catch([&] { r["b"]["zz"]; });
  // The map b is the value of the key on line 2 (its first child is on line 3).
  EXPECT_EQ(e.file(), "mem.yaml");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(std::string(e.what()).rfind("mem.yaml:2: missing key 'b.zz'", 0), 0u) << e.what();
  ConfigError top = Catch([&] { r["zz"]; });
  EXPECT_EQ(std::string(top.what()).rfind("mem.yaml:1: missing key 'zz'", 0), 0u) << top.what();
}

TEST(ConfigNode, AsDoubleWrongTypeMessage) {
  ConfigNode r = ConfigNode::LoadString(kDoc, "mem.yaml");
  ConfigError e = Catch([&] { r["b"]["d"].AsDouble(); });
  EXPECT_STREQ(e.what(), "mem.yaml:4: key 'b.d': expected a number, found 'text'");
  EXPECT_EQ(e.message(), "key 'b.d': expected a number, found 'text'");
  ConfigError m = Catch([&] { r["b"].AsDouble(); });
  EXPECT_STREQ(m.what(), "mem.yaml:2: key 'b': expected a number, found a map");
  ConfigError l = Catch([&] { r["list"].AsDouble(); });
  EXPECT_TRUE(Contains(l.what(), "mem.yaml:5: key 'list': expected a number, found a list")) << l.what();
  ConfigError range = Catch([&] { r["a"].AsDouble(0, 1); });
  EXPECT_TRUE(Contains(range.what(), "mem.yaml:1: key 'a': value 1.5 is out of range; expected 0 to 1"))
      << range.what();
  ConfigError i = Catch([&] { r["a"].AsInt(); });
  EXPECT_TRUE(Contains(i.what(), "mem.yaml:1: key 'a': expected an integer, found '1.5'")) << i.what();
  ConfigError b = Catch([&] { r["a"].AsBool(); });
  EXPECT_TRUE(Contains(b.what(), "mem.yaml:1: key 'a': expected true or false")) << b.what();
  ConfigError ds = Catch([&] { r["list"].AsDoubles(); });  // element 0 is a map
  EXPECT_TRUE(Contains(ds.what(), "mem.yaml:6: key 'list[0]': expected a number, found a map"))
      << ds.what();
}

TEST(ConfigNode, GetDoubleDefaultIsWrittenIntoDump) {
  ConfigNode r = ConfigNode::LoadString("trial:\n  duration_s: 2\n", "trial.yaml");
  ConfigNode t = r["trial"];
  EXPECT_DOUBLE_EQ(t.GetDouble("duration_s", 9.0), 2.0);  // present: the file's value
  EXPECT_DOUBLE_EQ(t.GetDouble("speed_m_s", 0.25), 0.25);   // absent: the fallback...
  EXPECT_EQ(t.GetInt("repeats", 3), 3);
  EXPECT_EQ(t.GetString("mode", "walk"), "walk");
  EXPECT_FALSE(t.GetBool("record", false));
  EXPECT_DOUBLE_EQ(t.GetDouble("step_s", 0.1), 0.1);
  // ...which is now in the document, so Dump() shows the resolved config.
  const std::string dump = r.Dump();
  EXPECT_TRUE(Contains(dump, "duration_s: 2")) << dump;
  EXPECT_TRUE(Contains(dump, "speed_m_s: 0.25")) << dump;
  EXPECT_TRUE(Contains(dump, "repeats: 3")) << dump;
  EXPECT_TRUE(Contains(dump, "mode: walk")) << dump;
  EXPECT_TRUE(Contains(dump, "record: false")) << dump;
  EXPECT_TRUE(t.Has("speed_m_s"));
  // The written text reads back to the same double (0.1 is not exact in binary).
  EXPECT_EQ(t["step_s"].AsDouble(), 0.1);
  ConfigNode again = ConfigNode::LoadString(dump, "dump");
  EXPECT_EQ(again["trial"]["step_s"].AsDouble(), 0.1);
  EXPECT_EQ(again["trial"]["speed_m_s"].AsDouble(), 0.25);
  // A second call with another fallback keeps the first resolved value.
  EXPECT_DOUBLE_EQ(t.GetDouble("speed_m_s", 7.0), 0.25);
}

// One suggestion helper for every name a user types (issue 20 item 1).
TEST(DidYouMean, SuggestsTheCloseNamesOnly) {
  using salamander::ClosestNames;
  using salamander::DidYouMean;
  const std::vector<std::string> params = {"gait", "frequency_Hz", "onset_s", "axial_amplitude", "tail_amplitude"};
  EXPECT_EQ(DidYouMean("frequncy_Hz", params), " (did you mean 'frequency_Hz'?)");
  EXPECT_EQ(DidYouMean("FREQUENCY_hz", params), " (did you mean 'frequency_Hz'?)");  // case ignored
  EXPECT_EQ(DidYouMean("cgp", {"cpg", "prescribed", "tonic"}), " (did you mean 'cpg'?)");  // a transposition
  EXPECT_EQ(DidYouMean("--sumary-json", {"--summary-json", "--timing-json", "--seed"}),
            " (did you mean '--summary-json'?)");
  // Nothing close: no suggestion (the caller keeps the known list); a one-letter name is never
  // "close" by replacing its only letter.
  EXPECT_EQ(DidYouMean("stiffness", params), "");
  EXPECT_EQ(DidYouMean("w", {"x", "y"}), "");
  EXPECT_EQ(DidYouMean("gait", params), "");  // the name itself is not a suggestion
  // The nearest first, at most three, joined with "or".
  EXPECT_EQ(ClosestNames("amp", {"amp1", "amp2", "amp3", "amp4", "ampere"}),
            (std::vector<std::string>{"amp1", "amp2", "amp3"}));
  EXPECT_EQ(DidYouMean("tail_amplitud", {"tail_amplitude", "tail_amplitudes"}),
            " (did you mean 'tail_amplitude' or 'tail_amplitudes'?)");
}

TEST(ConfigNode, CheckKeysListsTheKnownKeys) {
  ConfigNode r = ConfigNode::LoadString("alpha: 1\nbetta: 2\n", "keys.yaml");
  EXPECT_NO_THROW(r.CheckKeys({"alpha", "betta"}));
  ConfigError e = Catch([&] { r.CheckKeys({"alpha", "beta", "gamma"}); });
  EXPECT_STREQ(e.what(),
               "keys.yaml:2: unknown key 'betta' at the top level (did you mean 'beta'?); known keys: alpha, beta, "
               "gamma");
  ConfigNode n = ConfigNode::LoadString("outer:\n  x: 1\n  y: 2\n  w: 3\n", "nested.yaml");
  ConfigError f = Catch([&] { n["outer"].CheckKeys({"x", "y"}); });
  EXPECT_STREQ(f.what(), "nested.yaml:4: unknown key 'outer.w' in 'outer'; known keys: x, y");
  // A key whose value is a block map is reported on the key's line, not its first child's.
  ConfigNode b = ConfigNode::LoadString("x: 1\nextra:\n  colour: green\n", "block.yaml");
  ConfigError g = Catch([&] { b.CheckKeys({"x"}); });
  EXPECT_EQ(g.line(), 2) << g.what();
}

TEST(ConfigNode, SetCreatesMapsAndItsErrorsNameTheSource) {
  ConfigNode r = ConfigNode::LoadString("a: 1\nb:\n  c: 2\n", "base.yaml");
  r.Set("x.y.z", "3.5", "--set 1");
  ASSERT_TRUE(r.Has("x"));
  EXPECT_TRUE(r["x"].IsMap());
  EXPECT_TRUE(r["x"]["y"].IsMap());
  EXPECT_DOUBLE_EQ(r["x"]["y"]["z"].AsDouble(), 3.5);
  r.Set("b.c", "4", "--set 2");  // replaces an existing value
  EXPECT_DOUBLE_EQ(r["b"]["c"].AsDouble(), 4.0);
  r["b"].Set("e", "[1, 2]", "--set 3");  // relative to a child node
  EXPECT_EQ(r["b"]["e"].AsDoubles(), (std::vector<double>{1, 2}));
  EXPECT_TRUE(Contains(r.Dump(), "z: 3.5"));

  // Errors on a value that came from --set name the --set, not the file.
  r.Set("b.c", "fast", "--set 4");
  ConfigError t = Catch([&] { r["b"]["c"].AsDouble(); });
  EXPECT_EQ(t.file(), "--set 4");
  EXPECT_STREQ(t.what(), "--set 4:0: key 'b.c': expected a number, found 'fast'");
  // The rest of the file still names the file.
  EXPECT_EQ(r["a"].where(), "base.yaml:1");

  ConfigError not_map = Catch([&] { r.Set("a.q", "1", "--set 5"); });
  EXPECT_EQ(not_map.file(), "--set 5");
  EXPECT_TRUE(Contains(not_map.what(), "'a' is not a map")) << not_map.what();
  ConfigError empty_part = Catch([&] { r.Set("a..q", "1", "--set 6"); });
  EXPECT_EQ(empty_part.file(), "--set 6");
  EXPECT_TRUE(Contains(empty_part.what(), "malformed key 'a..q'")) << empty_part.what();
  ConfigError empty_key = Catch([&] { r.Set("", "1", "--set 7"); });
  EXPECT_EQ(empty_key.file(), "--set 7");
  ConfigError bad_yaml = Catch([&] { r.Set("k", "[1,", "--set 8"); });
  EXPECT_EQ(bad_yaml.file(), "--set 8");
  EXPECT_TRUE(Contains(bad_yaml.what(), "'k' is not valid YAML")) << bad_yaml.what();
  ConfigError nan = Catch([&] { r.Set("k", ".nan", "--set 9"); });
  EXPECT_EQ(nan.file(), "--set 9");
  EXPECT_EQ(nan.line(), 0);
  EXPECT_TRUE(Contains(nan.what(), "of 'k'")) << nan.what();
  EXPECT_TRUE(Contains(nan.what(), "non-finite")) << nan.what();
  ConfigError alias = Catch([&] { r.Set("k", "&a 1", "--set 10"); });
  EXPECT_EQ(alias.file(), "--set 10");
  EXPECT_TRUE(Contains(alias.what(), "anchors")) << alias.what();
}

TEST(ConfigNode, StrictLoadingRejectsWithLine) {
  struct Case {
    const char* text;
    int line;
    const char* part;
  };
  const std::vector<Case> cases = {
      {"a: 1\nb:\n  c: 1\n  c: 2\n", 4, "duplicate key 'b.c'"},
      {"a: &x 1\nb: *x\n", 1, "key 'a': YAML anchors (&name) are not allowed"},
      {"a: 1\nb: *x\n", 2, "YAML syntax error"},
      {"a: 1\nb:\n  - 1\n  - .nan\n", 4, "key 'b[1]': non-finite number '.nan'"},
      {"a: -.inf\n", 1, "key 'a': non-finite number '-.inf'"},
      {"a: 1e999\n", 1, "key 'a': number '1e999' overflows"},
      {"a: 1\nb: [1, 2\n", 3, "YAML syntax error"},
      {"a: 1\n---\nb: 2\n", 1, "more than one YAML document"},
      {"- 1\n- 2\n", 1, "expected a map of keys at the top level"},
  };
  for (const Case& c : cases) {
    ConfigError e = Catch([&] { ConfigNode::LoadString(c.text, "strict.yaml"); });
    const std::string prefix = "strict.yaml:" + std::to_string(c.line) + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << "text:\n" << c.text << "what: " << e.what();
    EXPECT_TRUE(Contains(e.what(), c.part)) << e.what();
  }
  // "nan" as a plain word inside a string is fine; so is a large finite number.
  EXPECT_NO_THROW(ConfigNode::LoadString("name: nanny\nbig: 1e300\n", "ok.yaml"));
}

TEST(ConfigNode, LoadFileMissingNamesThePath) {
  ConfigError e = Catch([] { ConfigNode::LoadFile("/nonexistent/dir/model.yaml"); });
  EXPECT_EQ(e.file(), "/nonexistent/dir/model.yaml");
  EXPECT_TRUE(Contains(e.what(), "cannot open")) << e.what();
}

TEST(ParseSetArgument, SplitsAndRejectsMalformed) {
  auto kv = ParseSetArgument("trial.duration_s=2.5");
  EXPECT_EQ(kv.first, "trial.duration_s");
  EXPECT_EQ(kv.second, "2.5");
  auto eq = ParseSetArgument("a=b=c");  // the first '=' splits
  EXPECT_EQ(eq.first, "a");
  EXPECT_EQ(eq.second, "b=c");
  for (const char* bad : {"", "noequals", "=3", "a=", "a b=3", "a/b=1", "a;b=1"}) {
    ConfigError e = Catch([&] { ParseSetArgument(bad, "--set 2"); });
    EXPECT_EQ(e.file(), "--set 2") << bad;
    EXPECT_EQ(e.line(), 0) << bad;
    EXPECT_EQ(std::string(e.what()).rfind("--set 2:0: ", 0), 0u) << e.what();
  }
  ConfigError d = Catch([] { ParseSetArgument("oops"); });
  EXPECT_EQ(d.file(), "--set");  // the default source
  EXPECT_TRUE(Contains(d.what(), "expected key=value, found 'oops'")) << d.what();
}

TEST(HashText, StableFnv1a64) {
  // Published FNV-1a 64-bit test vectors.
  EXPECT_EQ(HashText(""), "cbf29ce484222325");
  EXPECT_EQ(HashText("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(HashText("foobar"), "85944171f73967e8");
  const std::string text = "body:\n  segments: []\n";
  EXPECT_EQ(HashText(text), HashText(std::string(text)));
  EXPECT_NE(HashText(text), HashText(text + " "));
  EXPECT_EQ(HashText(text).size(), 16u);
}

}  // namespace
