// IPA -> viseme mapping (see viseme.hpp for the rules).
//
// The classification of IPA symbols follows their place of articulation and
// lip posture (IPA chart); the viseme classes are those of
// docs/reference-data.md: PP bilabial, FF labiodental, TH dental
// fricative, DD alveolar stop/tap, kk velar/uvular (and palatal stops), CH
// post-alveolar/alveolo-palatal/retroflex fricatives, SS alveolar sibilants,
// nn nasals and laterals (velar nasal -> kk, as N -> kk), RR rhotic
// approximants/trills and r-coloured vowels, aa open, E mid front/central,
// ih close front unrounded (and j), oh mid rounded, ou close rounded (and w).
// mien's choices where the reference is silent: front rounded vowels follow
// their lips (y ʏ ʉ -> ou, ø œ ɵ -> oh); uvular ʁ ʀ χ -> kk (no lip rounding,
// unlike English r); the tap ɾ -> DD (as t# -> DD); β ɸ -> PP (the lips come
// together for Spanish b/v); ɱ ʋ -> FF; ç -> CH; ʝ -> ih (as j); ɜ -> RR (as 3:).
#include <cstdint>

#include "mien/speech/viseme.hpp"
#include "utf8.hpp"

namespace mien::speech {

namespace {

enum class Cat : std::uint8_t { vowel, consonant, glottal, modifier, length, palatal_mod, rhotic_hook, unknown };
enum class Manner : std::uint8_t { none, stop, fricative, nasal, approximant };

struct Sym {
  Cat cat = Cat::unknown;
  Viseme v = Viseme::sil;
  Manner m = Manner::none;
  bool reduced = false;
};

constexpr Sym vow(Viseme v, bool reduced = false) { return {Cat::vowel, v, Manner::none, reduced}; }
constexpr Sym con(Viseme v, Manner m) { return {Cat::consonant, v, m, false}; }
constexpr Sym glottal() { return {Cat::glottal, Viseme::sil, Manner::none, false}; }
constexpr Sym modifier() { return {Cat::modifier, Viseme::sil, Manner::none, false}; }

constexpr Manner kStop = Manner::stop;
constexpr Manner kFric = Manner::fricative;
constexpr Manner kNasal = Manner::nasal;
constexpr Manner kAppr = Manner::approximant;

// `first_in_string`: ASCII '0' and '3' are espeak-ng vowel fall-backs only at
// the start of a name; elsewhere digits are variant numbers ("@2", "t2").
// Each symbol's class, row by row (the viseme classes as the header says).
struct Row {
  const char32_t* symbols;
  Sym sym;
};
constexpr Row kRows[] = {
    // ---- vowels ----
    {U"aɑæäʌɶáàâAV&", vow(Viseme::aa)},
    {U"ɐ", vow(Viseme::aa, true)},
    {U"eɛɘɤεëéèêE", vow(Viseme::E)},
    {U"ə@", vow(Viseme::E, true)},
    {U"iɪɨɯïíìîɩI", vow(Viseme::ih)},
    {U"ᵻ", vow(Viseme::ih, true)},
    {U"oɔɒøœɵɞöóòôOWY", vow(Viseme::oh)},
    {U"uʊyʏʉüúùûɷU", vow(Viseme::ou)},
    {U"ɝɜ", vow(Viseme::RR)},
    {U"ɚ", vow(Viseme::RR, true)},
    // ---- consonants ----
    {U"pbɓʘP", con(Viseme::PP, kStop)},
    {U"mᵐM", con(Viseme::PP, kNasal)},
    {U"ʙ", con(Viseme::PP, kAppr)},
    {U"ɸβΦφB", con(Viseme::PP, kFric)},
    {U"fvF", con(Viseme::FF, kFric)},
    {U"ɱ", con(Viseme::FF, kNasal)},
    {U"ʋⱱ", con(Viseme::FF, kAppr)},
    {U"θðTD", con(Viseme::TH, kFric)},
    {U"tdɗʈɖǀǃǂ", con(Viseme::DD, kStop)},
    {U"ɾɽ", con(Viseme::DD, kAppr)},
    {U"kgɡqɢcɟɠʛʄKGJ", con(Viseme::kk, kStop)},
    {U"ŋɴᵑN", con(Viseme::kk, kNasal)},
    {U"xχɣʁXQ", con(Viseme::kk, kFric)},
    {U"ʀɰR", con(Viseme::kk, kAppr)},
    {U"ʃʒɕʑʂʐçɧSZC", con(Viseme::CH, kFric)},
    {U"ʧʤʨʥ", con(Viseme::CH, kFric)},  // affricate ligatures
    {U"szʦʣ", con(Viseme::SS, kFric)},
    {U"nɲɳ", con(Viseme::nn, kNasal)},
    {U"lɫɭʎʟɺL", con(Viseme::nn, kAppr)},
    {U"ɬɮǁ", con(Viseme::nn, kFric)},  // lateral fricatives / click
    {U"j", con(Viseme::ih, kAppr)},
    {U"ʝ", con(Viseme::ih, kFric)},  // a fricative, so the affricate ɟʝ counts once (-> ih, as j)
    {U"wʍɥ", con(Viseme::ou, kAppr)},
    {U"rɹɻ", con(Viseme::RR, kAppr)},
    // ---- no shape of their own ----
    {U"hɦʔħʕʜʢʡH?", glottal()},
    // ---- marks ----
    {U"ːˑ:", {Cat::length, Viseme::sil, Manner::none, false}},
    {U"ʲ", {Cat::palatal_mod, Viseme::sil, Manner::none, false}},
    {U"˞", {Cat::rhotic_hook, Viseme::sil, Manner::none, false}},
    {U"ˈˌʰʱʷˠˤⁿˡʼˀ‿ᵝꜜꜛ˥˦˧˨˩", modifier()},
    // ASCII marks of espeak-ng's mnemonic fall-backs: # . - ` [ ] ^ * % ; , ' = ! | ~ / + and digits.
    {U"#.-`[]^*%;,'=!|~/+12456789 ", modifier()},
};

Sym classify(char32_t c, bool first_in_string) noexcept {
  // Combining diacritics (nasal, syllabic, tie bars, dental, ...).
  if ((c >= 0x0300 && c <= 0x036F) || (c >= 0x1DC0 && c <= 0x1DFF)) return modifier();
  if (c == U'0') return first_in_string ? vow(Viseme::oh) : modifier();
  if (c == U'3') return first_in_string ? vow(Viseme::RR) : modifier();
  if (c == 0) return {};
  for (const Row& row : kRows)
    for (const char32_t* p = row.symbols; *p != 0; ++p)
      if (*p == c) return row.sym;
  return {};
}

struct Elem {
  Viseme v;
  Cat cat;
  Manner m;
  bool reduced;
};

// The vowels and consonants of one phoneme name (the first 8), and the marks
// seen besides them.
struct Scan {
  Elem elems[8]{};
  std::size_t n = 0;
  bool glottal_seen = false, palatal_mod_seen = false, unknown_seen = false;
};

Scan scan(std::string_view ipa) noexcept {
  Scan r;
  std::size_t i = 0;
  bool first = true;
  while (i < ipa.size()) {
    const char32_t c = detail::next_code_point(ipa, i);
    const Sym s = classify(c, first);
    first = false;
    switch (s.cat) {
      case Cat::vowel:
      case Cat::consonant:
        if (r.n < 8) r.elems[r.n++] = {s.v, s.cat, s.m, s.reduced};
        break;
      case Cat::glottal: r.glottal_seen = true; break;
      case Cat::palatal_mod: r.palatal_mod_seen = true; break;
      case Cat::rhotic_hook:
        if (r.n > 0 && r.elems[r.n - 1].cat == Cat::vowel) r.elems[r.n - 1].v = Viseme::RR;
        break;
      case Cat::length:
      case Cat::modifier: break;
      case Cat::unknown: r.unknown_seen = true; break;
    }
  }
  return r;
}

// No vowel or consonant: a bare mark.
PhoneVisemes marks_only(const Scan& s) noexcept {
  PhoneVisemes out;
  if (s.unknown_seen) {
    out.kind = PhoneKind::unknown;
  } else if (s.palatal_mod_seen && !s.glottal_seen) {
    out.kind = PhoneKind::speech;  // a bare ʲ: palatal off-glide, like j
    out.first = Viseme::ih;
  } else {
    out.kind = PhoneKind::neighbour;  // h, ʔ, or a bare length/nasal mark
  }
  return out;
}

// One consonantal gesture: affricates and prenasalised stops count once.
Viseme consonant_viseme(const Scan& s) noexcept {
  if (s.n >= 2) {
    const Elem& a = s.elems[0];
    const Elem& b = s.elems[1];
    if (a.m == Manner::stop && b.m == Manner::fricative) return b.v;  // tʃ ts pf tɬ
    if (a.m == Manner::nasal && b.m == Manner::stop) return b.v;      // ᵐb ŋɡ nd
  }
  return s.elems[0].v;
}

// Vowel qualities (with consonants that are part of the phoneme, as in ɑːɹ,
// əl, ja), consecutive equal visemes collapsed; of a triphthong, a trailing
// reduced vowel dropped (aɪə -> aɪ), then the ends kept.
void vowel_halves(const Scan& s, PhoneVisemes& out) noexcept {
  Elem q[8];
  std::size_t m = 0;
  for (std::size_t k = 0; k < s.n; ++k) {
    if (m > 0 && q[m - 1].v == s.elems[k].v) continue;
    q[m++] = s.elems[k];
  }
  while (m > 2 && q[m - 1].cat == Cat::vowel && q[m - 1].reduced) --m;
  out.first = q[0].v;
  if (m >= 2) out.second = q[m - 1].v;
}

}  // namespace

PhoneVisemes visemes_for_ipa(std::string_view ipa) noexcept {
  PhoneVisemes out;
  ipa = detail::trim_incomplete_utf8(ipa);
  if (ipa.empty() || ipa.front() == '_') {
    out.kind = PhoneKind::pause;
    return out;
  }
  if (ipa.front() == '(') {  // language switch marker "(en)"
    out.kind = PhoneKind::neighbour;
    return out;
  }
  const Scan s = scan(ipa);
  if (s.n == 0) return marks_only(s);

  bool any_vowel = false, all_vowels_reduced = true;
  for (std::size_t k = 0; k < s.n; ++k) {
    if (s.elems[k].cat == Cat::vowel) {
      any_vowel = true;
      all_vowels_reduced = all_vowels_reduced && s.elems[k].reduced;
    }
  }
  out.kind = s.unknown_seen ? PhoneKind::unknown : PhoneKind::speech;
  if (!any_vowel) {
    out.first = consonant_viseme(s);
    return out;
  }
  out.reduced = all_vowels_reduced;
  vowel_halves(s, out);
  return out;
}

}  // namespace mien::speech
