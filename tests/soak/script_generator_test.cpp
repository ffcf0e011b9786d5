// The soak's script generator: repeatable from its seed, and what it writes
// is a valid script the front-end accepts (docs/markup.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mien/compose/session.hpp"
#include "script_generator.hpp"

namespace mien::soak {
namespace {

namespace fs = std::filesystem;

TEST(ScriptGenerator, SameSeedAndIndexSameChunk) {
  const ScriptGenerator a(5, {}), b(5, {});
  EXPECT_EQ(a.chunk(3, "x").script, b.chunk(3, "x").script);
  EXPECT_NE(a.chunk(3, "x").script, a.chunk(4, "x").script);
  EXPECT_NE(a.chunk(3, "x").script, ScriptGenerator(6, {}).chunk(3, "x").script);
}

TEST(ScriptGenerator, UsesEveryChannelAndSpeechRoute) {
  const ScriptGenerator g(1, {});
  std::string all;
  for (std::size_t i = 0; i < 4; ++i) all += g.chunk(i, "x").script;
  for (const char* tag : {"<EMOTIONDISPLAY", "<BLINK", "<CONVSIGNAL", "<GAZE", "<HEAD type=", "<HEAD time=",
                          "phones=", "textgrid=", "channel=\"speech\"", "channel=\"manipulator\"",
                          "random_blinks=\"on\""})
    EXPECT_NE(all.find(tag), std::string::npos) << tag;
}

TEST(ScriptGenerator, EspeakOnlyWhenAsked) {
  GeneratorOptions with;
  with.espeak = true;
  std::string on, off;
  for (std::size_t i = 0; i < 4; ++i) {
    on += ScriptGenerator(1, with).chunk(i, "x").script;
    off += ScriptGenerator(1, {}).chunk(i, "x").script;
  }
  EXPECT_NE(on.find(" text=\""), std::string::npos);
  EXPECT_EQ(off.find(" text=\""), std::string::npos);
}

TEST(ScriptGenerator, SomeChunksSpeakFromTimeZero) {
  // Where the lead-in is cut: the lips must still ramp from rest there.
  int at_zero = 0;
  for (std::uint64_t seed = 1; seed < 40; ++seed) {
    const std::string s = ScriptGenerator(seed, {}).chunk(0, "x").script;
    const auto at = s.find("<PHONEME time=\"");
    ASSERT_NE(at, std::string::npos);
    at_zero += std::stod(s.substr(at + 15)) == 0.0;
  }
  EXPECT_GT(at_zero, 0);
  EXPECT_LT(at_zero, 39);
}

TEST(ScriptGenerator, PriorityFromTheSeed) {
  EXPECT_EQ(ScriptGenerator(8, {}).priority(), kDefaultPriority);
  bool other = false;
  for (std::uint64_t s = 1; s < 4; ++s) other = other || ScriptGenerator(s, {}).priority() != kDefaultPriority;
  EXPECT_TRUE(other);
}

// Both rules are soaked: the default (graded) and the paper's, named in the
// chunks' CONFIG so that the engine and the checker play the one drawn.
TEST(ScriptGenerator, ResolutionFromTheSeed) {
  int paper = 0;
  for (std::uint64_t s = 1; s <= 12; ++s) {
    const ScriptGenerator g(s, {});
    const bool is_paper = g.resolution() == Resolution::paper;
    paper += is_paper;
    const std::string script = g.chunk(1, "x").script;
    EXPECT_NE(script.find(is_paper ? "resolution=\"paper\"" : "resolution=\"graded\""), std::string::npos) << s;
  }
  EXPECT_EQ(paper, 4);
}

TEST(ScriptGenerator, ChunksAreValidScripts) {
  const fs::path dir = fs::path(MIEN_SOAK_OUT) / "generator_test";
  fs::create_directories(dir);
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    const ScriptGenerator g(seed, {});
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string stem = "s" + std::to_string(seed) + "c" + std::to_string(i);
      const GeneratedChunk c = g.chunk(i, stem);
      for (const GeneratedFile& f : c.files) std::ofstream(dir / f.name) << f.content;
      const fs::path script = dir / (stem + ".xml");
      std::ofstream(script) << c.script;
      compose::LoadedScript loaded;
      std::ostringstream err;
      ASSERT_EQ(compose::load_for_run(script.string(), {}, loaded, err), firmware::kExitOk) << err.str();
      EXPECT_EQ(loaded.script.last_tick, 3000) << stem;
      EXPECT_FALSE(loaded.script.segments.empty()) << stem;
    }
  }
}

}  // namespace
}  // namespace mien::soak
