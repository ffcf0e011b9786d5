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
Sym classify(char32_t c, bool first_in_string) noexcept {
  using V = Viseme;
  // Combining diacritics (nasal, syllabic, tie bars, dental, ...).
  if ((c >= 0x0300 && c <= 0x036F) || (c >= 0x1DC0 && c <= 0x1DFF)) return modifier();
  switch (c) {
    // ---- vowels ----
    case U'a': case U'ɑ': case U'æ': case U'ä': case U'ʌ': case U'ɶ': case U'á': case U'à': case U'â':
    case U'A': case U'V': case U'&':
      return vow(V::aa);
    case U'ɐ':
      return vow(V::aa, true);
    case U'e': case U'ɛ': case U'ɘ': case U'ɤ': case U'ε': case U'ë': case U'é': case U'è': case U'ê':
    case U'E':
      return vow(V::E);
    case U'ə': case U'@':
      return vow(V::E, true);
    case U'i': case U'ɪ': case U'ɨ': case U'ɯ': case U'ï': case U'í': case U'ì': case U'î': case U'ɩ':
    case U'I':
      return vow(V::ih);
    case U'ᵻ':
      return vow(V::ih, true);
    case U'o': case U'ɔ': case U'ɒ': case U'ø': case U'œ': case U'ɵ': case U'ɞ': case U'ö': case U'ó':
    case U'ò': case U'ô': case U'O': case U'W': case U'Y':
      return vow(V::oh);
    case U'u': case U'ʊ': case U'y': case U'ʏ': case U'ʉ': case U'ü': case U'ú': case U'ù': case U'û':
    case U'ɷ': case U'U':
      return vow(V::ou);
    case U'ɝ': case U'ɜ':
      return vow(V::RR);
    case U'ɚ':
      return vow(V::RR, true);
    case U'0':
      return first_in_string ? vow(V::oh) : modifier();
    case U'3':
      return first_in_string ? vow(V::RR) : modifier();

    // ---- consonants ----
    case U'p': case U'b': case U'ɓ': case U'ʘ': case U'P':
      return con(V::PP, kStop);
    case U'm': case U'ᵐ': case U'M':
      return con(V::PP, kNasal);
    case U'ʙ':
      return con(V::PP, kAppr);
    case U'ɸ': case U'β': case U'Φ': case U'φ': case U'B':
      return con(V::PP, kFric);
    case U'f': case U'v': case U'F':
      return con(V::FF, kFric);
    case U'ɱ':
      return con(V::FF, kNasal);
    case U'ʋ': case U'ⱱ':
      return con(V::FF, kAppr);
    case U'θ': case U'ð': case U'T': case U'D':
      return con(V::TH, kFric);
    case U't': case U'd': case U'ɗ': case U'ʈ': case U'ɖ': case U'ǀ': case U'ǃ': case U'ǂ':
      return con(V::DD, kStop);
    case U'ɾ': case U'ɽ':
      return con(V::DD, kAppr);
    case U'k': case U'g': case U'ɡ': case U'q': case U'ɢ': case U'c': case U'ɟ': case U'ɠ': case U'ʛ':
    case U'ʄ': case U'K': case U'G': case U'J':
      return con(V::kk, kStop);
    case U'ŋ': case U'ɴ': case U'ᵑ': case U'N':
      return con(V::kk, kNasal);
    case U'x': case U'χ': case U'ɣ': case U'ʁ': case U'X': case U'Q':
      return con(V::kk, kFric);
    case U'ʀ': case U'ɰ': case U'R':
      return con(V::kk, kAppr);
    case U'ʃ': case U'ʒ': case U'ɕ': case U'ʑ': case U'ʂ': case U'ʐ': case U'ç': case U'ɧ': case U'S':
    case U'Z': case U'C':
      return con(V::CH, kFric);
    case U'ʧ': case U'ʤ': case U'ʨ': case U'ʥ':
      return con(V::CH, kFric);  // affricate ligatures
    case U's': case U'z': case U'ʦ': case U'ʣ':
      return con(V::SS, kFric);
    case U'n': case U'ɲ': case U'ɳ':
      return con(V::nn, kNasal);
    case U'l': case U'ɫ': case U'ɭ': case U'ʎ': case U'ʟ': case U'ɺ': case U'L':
      return con(V::nn, kAppr);
    case U'ɬ': case U'ɮ': case U'ǁ':
      return con(V::nn, kFric);  // lateral fricatives / click
    case U'j':
      return con(V::ih, kAppr);
    case U'ʝ':
      return con(V::ih, kFric);  // a fricative, so the affricate ɟʝ counts once (-> ih, as j)
    case U'w': case U'ʍ': case U'ɥ':
      return con(V::ou, kAppr);
    case U'r': case U'ɹ': case U'ɻ':
      return con(V::RR, kAppr);

    // ---- no shape of their own ----
    case U'h': case U'ɦ': case U'ʔ': case U'ħ': case U'ʕ': case U'ʜ': case U'ʢ': case U'ʡ': case U'H':
    case U'?':
      return glottal();

    // ---- marks ----
    case U'ː': case U'ˑ': case U':':
      return {Cat::length, V::sil, Manner::none, false};
    case U'ʲ':
      return {Cat::palatal_mod, V::sil, Manner::none, false};
    case U'˞':
      return {Cat::rhotic_hook, V::sil, Manner::none, false};
    case U'ˈ': case U'ˌ': case U'ʰ': case U'ʱ': case U'ʷ': case U'ˠ': case U'ˤ': case U'ⁿ': case U'ˡ':
    case U'ʼ': case U'ˀ': case U'‿': case U'ᵝ': case U'ꜜ': case U'ꜛ': case U'˥': case U'˦':
    case U'˧': case U'˨': case U'˩':
      return modifier();
    // ASCII marks of espeak-ng's mnemonic fall-backs: # . - ` [ ] ^ * % ; , ' = ! | ~ / + and digits.
    case U'#': case U'.': case U'-': case U'`': case U'[': case U']': case U'^': case U'*': case U'%':
    case U';': case U',': case U'\'': case U'=': case U'!': case U'|': case U'~': case U'/': case U'+':
    case U'1': case U'2': case U'4': case U'5': case U'6': case U'7': case U'8': case U'9': case U' ':
      return modifier();
    default:
      return {};
  }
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
