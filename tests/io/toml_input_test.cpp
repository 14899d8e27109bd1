#include "dedstream/io/toml_input.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <fmt/format.h>

#include "dedstream/io/case_error.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/model/presets.hpp"

using namespace dedstream;
using namespace dedstream::io;

namespace {
std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const CaseError& e) {
        return e.what();
    }
    return "(accepted)";
}
std::string repeated(const std::string& part, std::size_t n, const std::string& sep) {
    std::string out;
    for (std::size_t i = 0; i < n; ++i) out += (i ? sep : "") + part;
    return out;
}
std::filesystem::path scratch(const std::string& name) {
    const auto p = std::filesystem::temp_directory_path() / ("dedstream_toml_input_" + name);
    std::filesystem::remove_all(p);
    return p;
}
}  // namespace

// toml++ 3.3 recursed once per level and overflowed the stack (SIGSEGV) at ~50 000.
TEST(TomlInput, DeepDottedKeysAndHeadersAreRefusedBeforeTheParser) {
    const std::string key = repeated("a", 50000, ".") + " = 1\n";
    EXPECT_NE(message_of([&] {
                  parse_case_text(key, "deep.toml");
              }).find("deep.toml: the case file nests 50000 levels"),
              std::string::npos);
    const std::string header = fmt::format("[{}]\nx = 1\n", repeated("a", 50000, "."));
    EXPECT_NE(message_of([&] { parse_case_text(header, "h.toml"); }).find("nests"), std::string::npos);
    const std::string inline_tables = "x = " + repeated("{a = ", 300, "") + "1" + std::string(300, '}') + "\n";
    EXPECT_NE(message_of([&] { parse_case_text(inline_tables, "i.toml"); }).find("nests"), std::string::npos);
    EXPECT_NE(message_of([&] {
                  toml::table t;
                  apply_override(t, "powder.x=" + repeated("[", 5000, ""));
              }).find("nests"),
              std::string::npos);
}

// A byte the parser's key rule does not expect (fuzz_case_file's finding: a NUL after '[') is a parse error
// naming the line and column, in every build (toml++'s internal assertion, compiled with the library, is off).
TEST(TomlInput, AnUnexpectedByteInATableHeaderIsAParseError) {
    const std::string text = std::string("[\0@powder]\ngrains = 200\n", 24);
    const std::string message = message_of([&] { parse_case_text(text, "nul.toml"); });
    EXPECT_NE(message.find("nul.toml:1:2: malformed case file"), std::string::npos) << message;
}

// A non-ASCII character where the parser looks for whitespace (fuzz_sweep_file's finding: toml++ 3.3's character
// class reached `default: unreachable` for U+00A1, U+3001 and the rest of its first, twelfth and last blocks;
// io/toml.hpp makes that default "not whitespace") is a parse error naming it, under UBSan too.
TEST(TomlInput, ANonAsciiCharacterWhereWhitespaceMayBeIsAParseError) {
    const struct {
        std::string text, where, seen;
    } cases[] = {
        {"[powder]\n\u00a1grains = 200\n", "c.toml:2:1: malformed case file", "saw '\u00a1'"},
        {"[powder]\ngrains = 200 \u3001\n", "c.toml:2:14: malformed case file", "saw '\u3001'"},
        {"[powder]\ngrains = 200\u00e9\n", "c.toml:2:13: malformed case file", "saw '\u00e9'"},
        {"[powder]\ngrains = 200 \ufefe\n", "c.toml:2:14: malformed case file", "saw '\ufefe'"},
    };
    for (const auto& c : cases) {
        const std::string message = message_of([&] { parse_case_text(c.text, "c.toml"); });
        EXPECT_NE(message.find(c.where), std::string::npos) << message;
        EXPECT_NE(message.find(c.seen), std::string::npos) << message;
    }
    // What the class does hold is still whitespace, which TOML does not allow: toml++ names it as such.
    for (const std::string space : {"\u00a0", "\u3000", "\ufeff"}) {
        const std::string message = message_of([&] { parse_case_text("grains = 200" + space + "\n", "w.toml"); });
        EXPECT_NE(message.find("w.toml:1:13: malformed case file"), std::string::npos) << message;
        EXPECT_NE(message.find("expected space or tab"), std::string::npos) << message;
    }
}

TEST(TomlInput, DepthCountsKeysAndBracketsButNotStringsOrComments) {
    EXPECT_EQ(toml_nesting_depth("a = 1\n"), 1u);
    EXPECT_EQ(toml_nesting_depth("a.b = 1\n"), 2u);
    EXPECT_EQ(toml_nesting_depth("[grid.powder]\nradius_um = [15, 25]\n"), 4u);
    EXPECT_EQ(toml_nesting_depth("a = \"x.y.z.w.v\" # c.d.e.f.g.h\nb = 'p.q.r'\n"), 1u);
    EXPECT_EQ(toml_nesting_depth("a = \"\"\"x.\ny.z\"\"\"\nb = 1.5\n"), 1u);
    EXPECT_EQ(toml_nesting_depth("\"a.b.c\" = [1.5, 2.5, 3.5]\n"), 2u);
    EXPECT_EQ(toml_nesting_depth("x = {a.b = [{c = 1}]}\n"), 5u);
    // Every file dedstream writes or ships is far below the limit.
    EXPECT_LE(toml_nesting_depth(case_to_toml(model::default_case())), 3u);
}

TEST(TomlInput, OversizedTextIsRefusedWithItsSize) {
    const std::string big = "[powder]\nmaterial = \"" + std::string(max_toml_bytes, 'x') + "\"\n";
    const std::string msg = message_of([&] { parse_case_text(big, "big.toml"); });
    EXPECT_NE(msg.find("big.toml: the case file is"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at most 1048576 bytes"), std::string::npos) << msg;
}

// A 50 MB value was echoed in full (22 s to print).
TEST(TomlInput, LongValuesAreClippedInMessages) {
    const std::string msg = message_of([] {
        toml::table t;
        apply_override(t, "powder.material=\"" + std::string(60000, 'y') + "\"");
        build_case(t);
    });
    EXPECT_LT(msg.size(), 600u) << msg.size();
    EXPECT_NE(msg.find("(60000 characters)"), std::string::npos) << msg.substr(0, 300);
}

TEST(TomlInput, FilesThatAreNotRegularAreNamedForWhatTheyAre) {
    const auto dir = scratch("dir");
    std::filesystem::create_directories(dir);
    EXPECT_NE(message_of([&] { read_case_file(dir); }).find("it is a directory"), std::string::npos);
    EXPECT_NE(message_of([] { read_case_file("/dev/null"); }).find("not a regular file"), std::string::npos);
    const auto fifo = scratch("fifo");
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_NE(message_of([&] { read_case_file(fifo); }).find("not a regular file"), std::string::npos);
    EXPECT_NE(message_of([&] { read_case_file(dir / "nope.toml"); }).find("no such file"), std::string::npos);
    // An empty name ("powder.psd_file = \"\"") read as "cannot read powder.psd_file : no such file".
    EXPECT_NE(message_of([] {
                  read_input_file("", "powder.psd_file");
              }).find("cannot read powder.psd_file \"\": no file named"),
              std::string::npos);
    std::filesystem::remove_all(dir);
    std::filesystem::remove(fifo);
}

TEST(TomlInput, AnUnreadableFileSaysPermissionDenied) {
    if (geteuid() == 0) GTEST_SKIP() << "root reads any file";
    const auto p = scratch("secret.toml");
    std::ofstream(p) << "[powder]\n";
    std::filesystem::permissions(p, std::filesystem::perms::none);
    const std::string msg = message_of([&] { read_case_file(p); });
    EXPECT_NE(msg.find("Permission denied"), std::string::npos) << msg;
    EXPECT_EQ(msg.find(":0:0"), std::string::npos) << msg;
    std::filesystem::remove(p);
}

TEST(TomlInput, ClippedKeepsShortTextAndSaysHowLongTheRestWas) {
    EXPECT_EQ(clipped("short"), "short");
    EXPECT_EQ(clipped(std::string(100, 'z'), 10), "zzzzzzzzzz... (100 characters)");
    EXPECT_EQ(clipped(std::string("a\0b\n", 4)), "a\\x00b\\x0a");  // a NUL would end the message
}
