// espeak-ng synthesis: segments, timing, audio, voices, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <thread>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "mien/speech/espeak.hpp"

using namespace mien::speech;
using mien::Viseme;  // the engine's viseme set (mien/engine/viseme.hpp)
using mien::Expected;
using V = Viseme;

namespace {

// espeak_Initialize starts a thread. Under qemu-user 7.2 in some VMs
// pthread_create never returns; probe in a child process and skip instead of
// hanging the whole test run. The bound is long (30 s) so that a loaded
// machine, where starting a thread is slow but works, never skips.
bool threads_work() {
  static const bool ok = [] {
    const pid_t pid = ::fork();
    if (pid < 0) return true;
    if (pid == 0) {
      std::thread t([] {});
      t.join();
      ::_exit(0);
    }
    for (int i = 0; i < 3000; ++i) {  // 30 s
      int status = 0;
      if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) && WEXITSTATUS(status) == 0;
      ::usleep(10000);
    }
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    return false;
  }();
  return ok;
}

#define REQUIRE_ESPEAK()                                                                        \
  do {                                                                                          \
    if (!threads_work()) GTEST_SKIP() << "threads cannot start here (qemu-user?); espeak-ng needs one"; \
  } while (0)

// Contiguous, ordered, positive durations, opens and closes with sil, ends at
// the audio's end.
void expect_well_formed(const Synthesis& s, const std::string& what) {
  ASSERT_FALSE(s.segments.empty()) << what;
  EXPECT_EQ(s.segments.front().viseme, V::sil) << what;
  EXPECT_EQ(s.segments.back().viseme, V::sil) << what;
  EXPECT_EQ(s.segments.front().start_s, 0.0) << what;
  for (std::size_t i = 0; i < s.segments.size(); ++i) {
    const Segment& g = s.segments[i];
    EXPECT_LT(g.start_s, g.end_s) << what << " segment " << i;
    if (i + 1 < s.segments.size()) {
      EXPECT_EQ(g.end_s, s.segments[i + 1].start_s) << what << " segment " << i;  // exact
      EXPECT_FALSE(g.is_pause() && s.segments[i + 1].is_pause() && !g.borrowed &&
                   !s.segments[i + 1].borrowed)
          << what << ": two pauses in a row at " << i;
    }
  }
  // The last segment ends exactly at the end of the audio (boundaries are
  // sample positions: t = sample / rate).
  EXPECT_EQ(s.segments.back().end_s, s.duration_s()) << what;
  EXPECT_EQ(s.sample_rate, 22050) << what;
}

std::size_t count_viseme(const Synthesis& s, V v) {
  std::size_t n = 0;
  for (const Segment& g : s.segments) n += (g.viseme == v || (g.second_half && *g.second_half == v)) ? 1u : 0u;
  return n;
}

}  // namespace

// The paper's sentence (section 2).
TEST(Espeak, PapersSentenceEnUs) {
  REQUIRE_ESPEAK();
  Expected<Synthesis> r = synthesize("Oh really? I like it very much.", "en-us");
  ASSERT_TRUE(r) << r.error().message;
  const Synthesis& s = *r;
  expect_well_formed(s, "paper");
  EXPECT_EQ(s.samples.size(), s.sample_count);
  // Audio length equals the last segment's end to the sample (45 µs), far
  // inside the 1 ms the brief allows.
  EXPECT_NEAR(static_cast<double>(s.samples.size()) / s.sample_rate, s.segments.back().end_s, 1.0 / 22050);

  // Opens with the lead-in silence, then "Oh" = [oʊ], a diphthong oh + ou.
  ASSERT_GE(s.segments.size(), 3u);
  EXPECT_NEAR(s.segments[0].end_s, 0.05, 1.0 / 22050);
  const Segment& oh = s.segments[1];
  EXPECT_EQ(oh.ipa, "oʊ");
  EXPECT_EQ(oh.viseme, V::oh);
  ASSERT_TRUE(oh.second_half.has_value());
  EXPECT_EQ(*oh.second_half, V::ou);

  // "very": [v] -> FF; "much": [m] -> PP, [tʃ] -> CH; the clause pause after
  // "really?" is a sil segment of ~300 ms; audio is silent during lead-in.
  bool v_seen = false, m_seen = false, ch_seen = false, mid_pause = false;
  for (std::size_t i = 1; i + 1 < s.segments.size(); ++i) {
    const Segment& g = s.segments[i];
    if (g.ipa == "v") {
      v_seen = true;
      EXPECT_EQ(g.viseme, V::FF);
    }
    if (g.ipa == "m") m_seen = g.viseme == V::PP;
    if (g.ipa == "tʃ") ch_seen = g.viseme == V::CH;
    if (g.is_pause() && g.duration_s() > 0.2) mid_pause = true;
  }
  EXPECT_TRUE(v_seen);
  EXPECT_TRUE(m_seen);
  EXPECT_TRUE(ch_seen);
  EXPECT_TRUE(mid_pause);
  const auto lead = static_cast<std::size_t>(0.05 * 22050);
  for (std::size_t k = 0; k < lead; ++k) ASSERT_EQ(s.samples[k], 0) << k;
  // Real speech follows.
  int peak = 0;
  for (std::int16_t x : s.samples) peak = std::max(peak, std::abs(static_cast<int>(x)));
  EXPECT_GT(peak, 3000);
  // Total ≈ 2.3 s at the default rate.
  EXPECT_GT(s.duration_s(), 1.5);
  EXPECT_LT(s.duration_s(), 3.5);
}

TEST(Espeak, MnemonicsAlignWithIpa) {
  REQUIRE_ESPEAK();
  const std::vector<SynthRequest> rq = {{"Oh really? I like it very much.", "en-us", 0},
                                        {"Hello world.", "en-gb", 0}};
  Expected<std::vector<Synthesis>> r = synthesize_with_mnemonics(rq);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->size(), 2u);
  const Synthesis& s = (*r)[0];
  expect_well_formed(s, "paper (mnemonics)");
  std::string phonemes;
  for (const Segment& g : s.segments) phonemes += g.phoneme + " ";
  EXPECT_EQ(phonemes, "_ oU r i@ l i _ aI l aI k I t v E r i m V tS _ ");
  // The brief's cases: "oU" and "v".
  const Segment& oh = s.segments[1];
  EXPECT_EQ(oh.phoneme, "oU");
  EXPECT_EQ(oh.ipa, "oʊ");
  const Synthesis& h = (*r)[1];
  expect_well_formed(h, "hello (mnemonics)");
  EXPECT_EQ(h.segments[1].phoneme, "h");
  EXPECT_TRUE(h.segments[1].borrowed);
  EXPECT_EQ(h.segments[1].viseme, h.segments[2].viseme);  // h takes the next vowel's shape
}

// Every espeak-ng phoneme of real English speech: the mnemonic route and the
// IPA route give the same visemes, apart from deliberate accent differences.
TEST(Espeak, MnemonicAndIpaRoutesAgreeOnRealSpeech) {
  REQUIRE_ESPEAK();
  const std::string text =
      "Oh really? I like it very much. The quick brown fox jumps over the lazy dog. "
      "Peter Piper picked a peck of pickled peppers; she sells sea shells by the sea shore. "
      "How now brown cow, thirty thousand feathers on a thrush's throat. Judge the measure of the vision. "
      "Which witch is which? Their hair, near here, pure cure, poor tour, four doors, car star, bird word, "
      "letter water butter. Button, bottle, little, rhythm. Boy toy joy, oil, file, fire, hour, tower, player. "
      "Yes, you use the usual university. Father, bath, dance, can't, aunt. Beautiful photograph, potato, loch.";
  const std::vector<SynthRequest> rq = {{text, "en-us", 0}, {text, "en-gb", 0}, {text, "en-gb-x-rp", 0}};
  Expected<std::vector<Synthesis>> r = synthesize_with_mnemonics(rq);
  ASSERT_TRUE(r) << r.error().message;
  // (voice, mnemonic) pairs whose IPA differs on purpose from the British-based
  // mnemonic mapping: rhotic en-us vowels, the en-us unrounded LOT vowel, RP's
  // [əʊ] and [ɐ], the non-rhotic [ə] for "3" in en-gb.
  const std::set<std::string> deliberate = {
      "en-us 0",  "en-us 02",  "en-us A@",   "en-us O@", "en-us o@",  "en-us U@", "en-us e@",
      "en-us i@3", "en-gb oU", "en-gb 3",    "en-gb @",  "en-gb-x-rp oU", "en-gb-x-rp 3",
      "en-gb-x-rp @", "en-gb-x-rp aI@", "en-gb-x-rp aU@", "en-gb aI@", "en-gb aU@", "en-gb i",
      "en-gb-x-rp i", "en-gb i@3", "en-gb-x-rp i@3", "en-gb U@", "en-gb-x-rp U@", "en-gb-x-rp aa", "en-gb aa", "en-gb-x-rp 0", "en-gb 0"};
  std::map<std::string, std::string> mismatches;
  std::size_t compared = 0;
  for (std::size_t k = 0; k < rq.size(); ++k) {
    const Synthesis& s = (*r)[k];
    expect_well_formed(s, rq[k].voice);
    for (const Segment& g : s.segments) {
      if (g.is_pause() || g.borrowed || g.phoneme.empty()) continue;
      const MnemonicInfo* m = find_english_mnemonic(g.phoneme);
      ASSERT_NE(m, nullptr) << rq[k].voice << ": mnemonic '" << g.phoneme << "' missing from the English table";
      ++compared;
      const bool same = m->visemes.first == g.viseme && m->visemes.second == g.second_half;
      const std::string key = rq[k].voice + " " + g.phoneme;
      if (!same && deliberate.count(key) == 0) {
        mismatches[key] = "[" + g.ipa + "] IPA route " + viseme_label(g) + ", mnemonic route " +
                          std::string(viseme_name(m->visemes.first)) +
                          (m->visemes.second ? "+" + std::string(viseme_name(*m->visemes.second)) : "");
      }
    }
  }
  EXPECT_GT(compared, 600u);
  for (const auto& [k, v] : mismatches) ADD_FAILURE() << k << ": " << v;
}

struct LangCase {
  const char* voice;
  const char* text;
  std::vector<V> expected;  // must all appear
};

// IPA mapping without per-language tables: every segment maps to a viseme.
TEST(Espeak, EveryLanguageMapsThroughIpa) {
  REQUIRE_ESPEAK();
  const std::vector<LangCase> cases = {
      {"en-us", "Peter Piper picked a peck of pickled peppers.", {V::PP, V::kk, V::DD, V::ih}},
      {"en-gb", "My mother made marmalade with fresh oranges.", {V::PP, V::TH, V::CH, V::ou}},
      {"de", "Mama und Papa fahren mit dem Bus nach München, ich möchte ein Stück Brot.",
       {V::PP, V::FF, V::CH, V::ou, V::oh, V::kk}},
      {"fr", "Papa et maman boivent un bon vin blanc avec du pain.", {V::PP, V::FF, V::aa, V::oh, V::E, V::ou}},
      {"es", "Mi mamá y mi papá viven en una casa bonita junto al río.", {V::PP, V::RR, V::kk, V::SS}},
      {"fi", "Mummo ja pappa menivät kauppaan ostamaan ruokaa ja maitoa, isä ja äiti myös.", {V::PP, V::aa, V::ih, V::SS}},
      {"nl", "Papa en mama wonen in een mooi huis bij de zee.", {V::PP, V::FF, V::SS, V::oh}},
  };
  for (const LangCase& c : cases) {
    Expected<Synthesis> r = synthesize(c.text, c.voice);
    ASSERT_TRUE(r) << c.voice << ": " << r.error().message;
    expect_well_formed(*r, c.voice);
    std::size_t speech = 0;
    for (const Segment& g : r->segments) {
      if (g.is_pause()) continue;
      ++speech;
      if (!g.ipa.empty()) {
        const PhoneVisemes p = visemes_for_ipa(g.ipa);
        EXPECT_NE(p.kind, PhoneKind::unknown) << c.voice << ": unknown IPA [" << g.ipa << "]";
        EXPECT_NE(p.kind, PhoneKind::pause) << c.voice << ": [" << g.ipa << "]";
      }
    }
    EXPECT_GT(speech, 20u) << c.voice;
    for (V v : c.expected) EXPECT_GT(count_viseme(*r, v), 0u) << c.voice << " lacks " << viseme_name(v);
    // "Papa"/"Mama"/"Peter"/"My": a bilabial closure early in the sentence.
    bool early_pp = false;
    for (std::size_t i = 1; i < r->segments.size() && i < 5; ++i) early_pp |= r->segments[i].viseme == V::PP;
    EXPECT_TRUE(early_pp) << c.voice;
  }
}

// All installed voices (numbers are spoken in each language's own phonology):
// no IPA symbol espeak-ng reports is unknown to the mapping.
TEST(Espeak, NoUnknownIpaInAnyVoice) {
  REQUIRE_ESPEAK();
  Expected<std::vector<VoiceInfo>> voices = list_voices();
  ASSERT_TRUE(voices) << voices.error().message;
  EXPECT_GT(voices->size(), 100u);
  std::map<std::string, std::string> unknown;
  SynthOptions o;
  o.keep_audio = false;
  for (const VoiceInfo& v : *voices) {
    Expected<Synthesis> r = synthesize("0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 30 100 1000 1234567.",
                                     v.identifier, 0, o);
    ASSERT_TRUE(r) << v.identifier << ": " << r.error().message;
    expect_well_formed(*r, v.identifier);
    for (const Segment& g : r->segments) {
      if (!g.ipa.empty() && visemes_for_ipa(g.ipa).kind == PhoneKind::unknown) unknown[g.ipa] = v.identifier;
    }
  }
  for (const auto& [ipa, voice] : unknown) ADD_FAILURE() << "unknown IPA [" << ipa << "] from " << voice;
}

TEST(Espeak, VoiceNames) {
  REQUIRE_ESPEAK();
  for (const char* name : {"en-us", "en-gb", "en-GB", "EN-US", "de", "fr", "es", "fi", "nl", "gmw/en-GB-x-rp",
                           "English (America)", "en-gb-x-rp", "fr-be", "pt-br"}) {
    Expected<void> s = check_voice(name);
    EXPECT_TRUE(s) << name << ": " << (s ? "" : s.error().message);
  }
}

TEST(Espeak, UnknownVoiceIsAnError) {
  REQUIRE_ESPEAK();
  Expected<Synthesis> r = synthesize("Hello.", "xx-nowhere");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("unknown espeak-ng voice 'xx-nowhere'"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("espeak-ng --voices"), std::string::npos) << r.error().message;
  EXPECT_FALSE(check_voice("mb-en1"));
  EXPECT_FALSE(check_voice(""));
  // The next good call works (the wrapper re-selects the voice).
  EXPECT_TRUE(synthesize("Hello.", "en-us"));
}

TEST(Espeak, RateAndOtherErrors) {
  REQUIRE_ESPEAK();
  Expected<Synthesis> slow = synthesize("I like it very much.", "en-us", 100);
  Expected<Synthesis> fast = synthesize("I like it very much.", "en-us", 300);
  Expected<Synthesis> normal = synthesize("I like it very much.", "en-us", 0);
  ASSERT_TRUE(slow && fast && normal);
  EXPECT_GT(slow->duration_s(), normal->duration_s() * 1.3);
  EXPECT_LT(fast->duration_s(), normal->duration_s() * 0.8);
  expect_well_formed(*fast, "fast");
  Expected<Synthesis> bad = synthesize("Hello.", "en-us", 20);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("80..450"), std::string::npos) << bad.error().message;
  EXPECT_FALSE(synthesize("Hello.", "en-us", 1000));
  Expected<Synthesis> empty = synthesize("  \n", "en-us");
  ASSERT_FALSE(empty);
  EXPECT_NE(empty.error().message.find("empty text"), std::string::npos);
}

TEST(Espeak, OptionsLeadInTailAndNoAudio) {
  REQUIRE_ESPEAK();
  SynthOptions o;
  o.lead_in_s = 0.2;
  o.end_pause = false;
  o.min_tail_s = 0.1;
  Expected<Synthesis> r = synthesize("Hello.", "en-us", 0, o);
  ASSERT_TRUE(r) << r.error().message;
  expect_well_formed(*r, "options");
  EXPECT_NEAR(r->segments.front().end_s, 0.2, 1.0 / 22050);  // "Hello" has ~12 ms of its own; padded to 200
  EXPECT_GE(r->segments.back().duration_s(), 0.1 - 1e-9);
  o.keep_audio = false;
  Expected<Synthesis> q = synthesize("Hello.", "en-us", 0, o);
  ASSERT_TRUE(q);
  EXPECT_TRUE(q->samples.empty());
  EXPECT_GT(q->sample_count, 0u);
  expect_well_formed(*q, "no audio");
  o.lead_in_s = -1;
  EXPECT_FALSE(synthesize("Hello.", "en-us", 0, o));
}

// Phoneme input and a text that starts with a consonant.
TEST(Espeak, PhonemeInputAndPauses) {
  REQUIRE_ESPEAK();
  Expected<Synthesis> r = synthesize("[[h@l'oU]] pop.", "en-us");
  ASSERT_TRUE(r) << r.error().message;
  expect_well_formed(*r, "phoneme input");
  EXPECT_GT(count_viseme(*r, V::PP), 1u);
}

// espeak-ng failing to initialise names the Debian package. Runs in a fresh
// process (death-test machinery) because espeak-ng is initialised once.
TEST(EspeakDeathTest, MissingDataNamesThePackage) {
  REQUIRE_ESPEAK();  // the death-test child is started with clone(), which also fails there
  // threadsafe re-executes the binary: impossible under qemu-user (no
  // binfmt), where the cross build's ctest runs it. There "fast" (fork) is
  // used; ctest runs each test in a process of its own, so espeak-ng is not
  // initialised yet when the child forks.
  GTEST_FLAG_SET(death_test_style, MIEN_DEATH_TEST_STYLE);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "mien_speech_no_data";
  std::filesystem::create_directories(dir / "espeak-ng-data");
  EXPECT_EXIT(
      {
        ::setenv("ESPEAK_DATA_PATH", dir.c_str(), 1);
        Expected<Synthesis> r = synthesize("Hello.", "en-us");
        if (r) std::_Exit(3);
        std::fprintf(stderr, "MESSAGE: %s\n", r.error().message.c_str());
        const bool names_package = r.error().message.find("espeak-ng-data") != std::string::npos;
        // A second call reports the same, without retrying.
        Expected<Synthesis> again = synthesize("Hello.", "en-us");
        std::_Exit(names_package && !again ? 0 : 4);
      },
      ::testing::ExitedWithCode(0), "MESSAGE: espeak-ng failed to initialise.*espeak-ng-data");
}

namespace {

TEST(Espeak, WordsComeWithTheirTextAndStartTimes) {
  const std::string text = "Oh, really? I like it very much.";
  auto r = mien::speech::synthesize(text, "en-us");
  ASSERT_TRUE(r) << r.error().message;
  const auto& words = r->words;
  ASSERT_EQ(words.size(), 7u);
  const char* expected[] = {"Oh", "really", "I", "like", "it", "very", "much"};
  for (std::size_t i = 0; i < words.size(); ++i) {
    EXPECT_EQ(text.substr(words[i].text_begin, words[i].text_length), expected[i]) << i;
    if (i > 0) {
      EXPECT_GT(words[i].start_s, words[i - 1].start_s) << i;
    }
  }
  // A word starts where its first sound does (the lead-in silence before it).
  EXPECT_NEAR(words[0].start_s, r->segments.at(1).start_s, 0.02);
  EXPECT_LT(words.back().start_s, r->segments.back().start_s);
}

// espeak-ng speaks "from the" as one word (one word event, one transcribed
// word "f|r|V|m|D|@"): every word of the text still gets its own start, at
// its first sound, and its own stress, and the words of every clause keep
// theirs (a clause's transcription pairs with its own words, not the next
// clause's first).
TEST(Espeak, EveryWordOfTheTextHasItsOwnStartAndStress) {
  const std::string text =
      "The farmer watches from the porch. Every morning, he walks to the barn. In the evening, he sits on the "
      "porch. Oh, really? I like it.";
  auto r = mien::speech::synthesize(text, "en-us");
  ASSERT_TRUE(r) << r.error().message;
  std::vector<std::string> expected;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t b = text.find_first_not_of(" ,.?", i);
    if (b == std::string::npos) break;
    const std::size_t e = std::min(text.find_first_of(" ,.?", b), text.size());
    expected.push_back(text.substr(b, e - b));
    i = e;
  }
  std::vector<const Word*> words;
  for (const Word& w : r->words)
    if (w.text_length > 0) words.push_back(&w);
  ASSERT_EQ(words.size(), expected.size());
  std::size_t paired = 0;  // words whose sounds are as many as their transcribed phonemes
  for (std::size_t i = 0; i < words.size(); ++i) {
    const Word& w = *words[i];
    EXPECT_EQ(text.substr(w.text_begin, w.text_length), expected[i]) << i;
    EXPECT_GE(w.stress, 0) << expected[i];
    if (i > 0) {
      EXPECT_GT(w.start_s, words[i - 1]->start_s) << expected[i];
    }
    const double next = i + 1 < words.size() ? words[i + 1]->start_s : 1e9;
    std::vector<const Segment*> sounds;
    for (const Segment& s : r->segments)
      if (s.ipa != "_" && s.start_s >= w.start_s - 1e-9 && s.start_s < next - 1e-9) sounds.push_back(&s);
    ASSERT_FALSE(sounds.empty()) << expected[i];
    paired += sounds.size() == w.phoneme_count;
    if (expected[i] == "the" && i + 1 < words.size() && expected[i + 1] != "barn") {
      EXPECT_EQ(sounds.front()->ipa, "ð") << "'the' (joined to the word before) starts at its own first sound, at "
                                           << w.start_s;
      EXPECT_EQ(w.stress, 0) << "a function word";
    }
  }
  const auto find = [&](const char* word, std::size_t from) {
    for (std::size_t i = from; i < words.size(); ++i)
      if (expected[i] == word) return words[i];
    return static_cast<const Word*>(nullptr);
  };
  ASSERT_NE(find("porch", 0), nullptr);
  EXPECT_EQ(find("porch", 0)->stress, 2);
  EXPECT_EQ(find("Every", 0)->stress, 2) << "a clause's first word keeps its own stress";
  EXPECT_EQ(find("evening", 0)->stress, 2);
  EXPECT_EQ(find("like", 0)->stress, 2) << "after a one-letter word opening a clause";
  std::printf("%zu of %zu words with as many sounds as transcribed phonemes\n", paired, words.size());
  EXPECT_GE(paired, words.size() * 9 / 10);
}

}  // namespace
