// The TOML depth bound (src/io/toml_reader.cpp, issue 23): the scan before toml++ parses counts what toml++
// will build, through strings, comments and every kind of key, and the table toml++ made is measured again.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "io/toml_reader.hpp"

namespace stigmergy {
namespace {

// The depth the scan finds: the least limit it lets pass (0 for an empty text).
int scanned_depth(const std::string& text) {
  for (int limit = 0; limit < 1000; ++limit)
    if (toml_depth_exceeded_at(text, limit) == 0) return limit;
  return 1000;
}

int parsed_depth(const std::string& text) { return toml_depth(toml::parse(text), 1000).depth; }

TEST(TomlDepthScan, CountsKeysHeadersArraysAndInlineTables) {
  EXPECT_EQ(scanned_depth(""), 0);
  EXPECT_EQ(scanned_depth("a = 1\n"), 1);
  EXPECT_EQ(scanned_depth("a.b.c = 1\n"), 3);
  EXPECT_EQ(scanned_depth("a . \"b\" . 'c' = 1\n"), 3);  // whitespace and quoted parts
  EXPECT_EQ(scanned_depth("[a.b]\nc = 1\n"), 3);
  EXPECT_EQ(scanned_depth("[[a]]\nb = [1, [2, [3]]]\n"), 6);  // a, its element, b, and b's arrays
  EXPECT_EQ(scanned_depth("x = { a.b = { c = [] } }\n"), 4);
  EXPECT_EQ(scanned_depth("x = [\n  1, # a comment [[[[\n  [2],\n]\n"), 3);  // arrays span lines
}

TEST(TomlDepthScan, StringsAndCommentsHideNothingAndCountNothing) {
  EXPECT_EQ(scanned_depth("a = \"[[[[{{{{.a.a.a\"\n"), 1);
  EXPECT_EQ(scanned_depth("a = 'x.y.z[[[['\n"), 1);
  EXPECT_EQ(scanned_depth("a = \"\\\"[[[\" # [[[[\n"), 1);  // an escaped quote does not end it
  EXPECT_EQ(scanned_depth("a = \"\"\"\n[[[[\n]]]]\"\"\"\nb.c.d = 1\n"), 3);  // multi-line basic
  EXPECT_EQ(scanned_depth("a = '''\n[[[[\n'''\n"), 1);
  EXPECT_EQ(scanned_depth("# [[[[[[[[\n"), 0);
  // Up to two quotes before the closing three are the string's: what follows is a key, and counts.
  EXPECT_EQ(scanned_depth("a = { b = \"\"\"x\"\"\"\", c.c.c.c = 1 }\n"), 5);
  EXPECT_EQ(parsed_depth("a = { b = \"\"\"x\"\"\"\", c.c.c.c = 1 }\n"), 5);
  EXPECT_EQ(scanned_depth("a = { b = '''x''''', c.c.c.c = 1 }\n"), 5);
  EXPECT_EQ(scanned_depth("a = { b = '''x'''', c.c.c.c = 1 }\n"), 5);
}

TEST(TomlDepthScan, NamesTheFirstLineBeyondTheLimit) {
  EXPECT_EQ(toml_depth_exceeded_at("a = 1\nb = 2\nc.d.e = 3\nf.g.h.i = 4\n", 2), 3);
  EXPECT_EQ(toml_depth_exceeded_at("x = \"\"\"\n\n\n\"\"\"\n[a.b.c]\n", 2), 5);  // lines inside strings count
}

TEST(TomlDepthScan, AnyBytesEndTheScanWithoutHarm) {
  // Unterminated strings, unclosed brackets, stray closers, NULs: the scan ends, linear and in bounds.
  for (const std::string& text : {std::string("a = \"unterminated\n[b.c.d]\n"), std::string("a = [[[[\n"),
                                 std::string("]]]]}}}}\n===\n"), std::string("a = '''never closed"),
                                 std::string("\0[a.b.c]\0", 9), std::string("a = \"\\"), std::string("[[")})
    (void)scanned_depth(text);
  EXPECT_EQ(toml_depth_exceeded_at("a = \"open\n[x.y.z]\n", 2), 2);  // a string ends at its line's end
}

// Random documents of dotted keys, headers, arrays, inline tables and strings that hold brackets and dots:
// without arrays of tables the scan's count is the depth toml++ builds, exactly.
std::string random_value(std::mt19937& rng, int budget);

std::string random_key(std::mt19937& rng) {
  std::string key;
  const int parts = 1 + static_cast<int>(rng() % 3);
  for (int p = 0; p < parts; ++p) {
    if (p) key += rng() % 2 ? "." : " . ";
    switch (rng() % 3) {
      case 0: key += "k" + std::to_string(rng() % 1000); break;
      case 1: key += "\"q.[{" + std::to_string(rng() % 1000) + "\""; break;
      default: key += "'l]}." + std::to_string(rng() % 1000) + "'"; break;
    }
  }
  return key;
}

std::string random_value(std::mt19937& rng, int budget) {
  const auto kind = budget > 0 ? rng() % 6 : rng() % 3;
  switch (kind) {
    case 0: return std::to_string(rng() % 100) + ".5";
    case 1: return "\"s[{.\\\"}]\"";
    case 2: return "\"\"\"m\n[[x]]\n\"\"\"";
    case 3: case 4: {
      std::string out = "[";
      const int n = static_cast<int>(rng() % 3);
      for (int i = 0; i < n; ++i) out += (i ? ", " : "") + random_value(rng, budget - 1);
      return out + (rng() % 2 ? ",\n]" : "]");
    }
    default: {
      std::string out = "{ ";
      const int n = static_cast<int>(rng() % 3);
      for (int i = 0; i < n; ++i) out += (i ? ", " : "") + random_key(rng) + " = " + random_value(rng, budget - 1);
      return out + " }";
    }
  }
}

TEST(TomlDepthScan, CountsWhatTomlppBuildsOnRandomDocuments) {
  std::mt19937 rng(23);
  int documents = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string text;
    const int statements = 1 + static_cast<int>(rng() % 6);
    for (int i = 0; i < statements; ++i) {
      if (rng() % 4 == 0) text += "[" + random_key(rng) + "]  # [[[\n";
      text += random_key(rng) + " = " + random_value(rng, static_cast<int>(rng() % 6)) + "\n";
    }
    int parsed = 0;
    try {
      parsed = parsed_depth(text);
    } catch (const toml::parse_error&) {
      continue;  // a key defined twice: not a document
    }
    ++documents;
    ASSERT_EQ(scanned_depth(text), parsed) << text;
  }
  EXPECT_GT(documents, 1000);
}

TEST(TomlDepth, ArraysOfTablesCountTwiceAndTheParseRefusesThem) {
  std::string text;
  for (int k = 1; k <= 40; ++k) {
    text += "[[a";
    for (int i = 1; i < k; ++i) text += ".a";
    text += "]]\n";
  }
  EXPECT_EQ(toml_depth_exceeded_at(text, kMaxTomlDepth), 0);  // the scan sees 41 levels
  const TomlDepth d = toml_depth(toml::parse(text), kMaxTomlDepth);
  EXPECT_EQ(d.depth, 80);
  EXPECT_EQ(d.first_line_beyond, 33);  // [[a.a...]] of 33 parts: 66 levels
  try {
    (void)parse_toml_text(text, "aot.toml");
    FAIL() << "parsed";
  } catch (const InputError& e) {
    EXPECT_EQ(e.problems().at(0).line(), "aot.toml:33: nested more than 64 levels deep (tables, arrays and the parts "
                                         "of dotted keys count a level each)");
  }
}

}  // namespace
}  // namespace stigmergy
