// mien parameters -> FACS action units -> ARKit blendshapes (docs/export.md).
// Muscle to AU follows FACS (Ekman & Friesen): zygomatic major AU12,
// triangularis (depressor anguli oris) AU15, risorius AU20, depressor labii
// AU16, mentalis AU17, orbicularis oris AU18/22 (funneler) and AU24
// (pressor), frontalis medialis AU1, lateralis AU2, corrugator / depressor
// supercilii / procerus (depressor glabellae) AU4, levator labii superioris
// alaeque nasi AU9, levator labii superioris AU10, zygomatic minor AU11,
// levator palpebrae superioris AU5, orbicularis oculi pars orbitalis AU6,
// pars palpebralis AU45 (blink), the jaw AU26/27.
#include "mien/exporter/mapping.hpp"

namespace mien::exporter {
namespace {

using P = Param;

constexpr BlendshapeMapping one(std::string_view a, std::string_view l, std::string_view au, P p, float w,
                                std::string_view note = {}) {
  return {a, l, au, Combine::sum, {{{p, w}, {p, 0}, {p, 0}}}, 1, note};
}
constexpr BlendshapeMapping two(std::string_view a, std::string_view l, std::string_view au, P p, float w, P q,
                                float v, std::string_view note = {}) {
  return {a, l, au, Combine::sum, {{{p, w}, {q, v}, {q, 0}}}, 2, note};
}
constexpr BlendshapeMapping three(std::string_view a, std::string_view l, std::string_view au, P p, float w, P q,
                                  float v, P r, float u, std::string_view note = {}) {
  return {a, l, au, Combine::sum, {{{p, w}, {q, v}, {r, u}}}, 3, note};
}
constexpr BlendshapeMapping none(std::string_view a, std::string_view l, std::string_view au, std::string_view why) {
  return {a, l, au, Combine::unmapped, {{{P::masseter, 0}, {P::masseter, 0}, {P::masseter, 0}}}, 0, why};
}

constexpr std::string_view kGazeNote = "the eyes move together (eye_yaw, eye_pitch); the positive or negative part";

}  // namespace

const std::array<BlendshapeMapping, kBlendshapeCount> kArkitMapping = {{
    one("eyeBlinkLeft", "EyeBlinkLeft", "AU45", P::orbicularis_oculi_palpebralis_l, 1),
    one("eyeLookDownLeft", "EyeLookDownLeft", "AU64", P::eye_pitch, -1, kGazeNote),
    one("eyeLookInLeft", "EyeLookInLeft", "AU62", P::eye_yaw, -1, kGazeNote),
    one("eyeLookOutLeft", "EyeLookOutLeft", "AU61", P::eye_yaw, 1, kGazeNote),
    one("eyeLookUpLeft", "EyeLookUpLeft", "AU63", P::eye_pitch, 1, kGazeNote),
    one("eyeSquintLeft", "EyeSquintLeft", "AU6/AU7", P::orbicularis_oculi_orbitalis_l, 0.5f,
        "the cheek raiser narrows the eye from below; mien has no separate lid tightener (AU7)"),
    one("eyeWideLeft", "EyeWideLeft", "AU5", P::levator_palpebrae_superioris_l, 1),
    one("eyeBlinkRight", "EyeBlinkRight", "AU45", P::orbicularis_oculi_palpebralis_r, 1),
    one("eyeLookDownRight", "EyeLookDownRight", "AU64", P::eye_pitch, -1, kGazeNote),
    one("eyeLookInRight", "EyeLookInRight", "AU61", P::eye_yaw, 1, kGazeNote),
    one("eyeLookOutRight", "EyeLookOutRight", "AU62", P::eye_yaw, -1, kGazeNote),
    one("eyeLookUpRight", "EyeLookUpRight", "AU63", P::eye_pitch, 1, kGazeNote),
    one("eyeSquintRight", "EyeSquintRight", "AU6/AU7", P::orbicularis_oculi_orbitalis_r, 0.5f,
        "the cheek raiser narrows the eye from below; mien has no separate lid tightener (AU7)"),
    one("eyeWideRight", "EyeWideRight", "AU5", P::levator_palpebrae_superioris_r, 1),
    none("jawForward", "JawForward", "AU29", "mien's jaw only opens (masseter); no protrusion parameter"),
    none("jawRight", "JawRight", "AU30", "no sideways jaw parameter"),
    none("jawLeft", "JawLeft", "AU30", "no sideways jaw parameter"),
    one("jawOpen", "JawOpen", "AU26/AU27", P::masseter, 1, "masseter is mien's jaw opening"),
    {"mouthClose", "MouthClose", "AU24 with AU26", Combine::min,
     {{{P::orbicularis_oris_pressor, 1}, {P::masseter, 1}, {P::masseter, 0}}}, 2,
     "corrective: lips closed while the jaw is open, min(pressor, masseter), so jawOpen + mouthClose keeps the lips "
     "together"},
    one("mouthFunnel", "MouthFunnel", "AU22", P::orbicularis_oris_funneler, 1),
    one("mouthPucker", "MouthPucker", "AU18", P::orbicularis_oris_funneler, 0.7f,
        "mien has one rounding muscle (the funneler); pucker follows it at 0.7"),
    none("mouthRight", "MouthRight", "-", "no sideways lip shift in mien"),
    none("mouthLeft", "MouthLeft", "-", "no sideways lip shift in mien"),
    one("mouthSmileLeft", "MouthSmileLeft", "AU12", P::zygomatic_major_l, 1),
    one("mouthSmileRight", "MouthSmileRight", "AU12", P::zygomatic_major_r, 1),
    one("mouthFrownLeft", "MouthFrownLeft", "AU15", P::triangularis_l, 1),
    one("mouthFrownRight", "MouthFrownRight", "AU15", P::triangularis_r, 1),
    none("mouthDimpleLeft", "MouthDimpleLeft", "AU14", "the buccinator is not one of mien's muscles"),
    none("mouthDimpleRight", "MouthDimpleRight", "AU14", "the buccinator is not one of mien's muscles"),
    one("mouthStretchLeft", "MouthStretchLeft", "AU20", P::risorius_l, 1),
    one("mouthStretchRight", "MouthStretchRight", "AU20", P::risorius_r, 1),
    none("mouthRollLower", "MouthRollLower", "AU28", "no lip-suck parameter"),
    none("mouthRollUpper", "MouthRollUpper", "AU28", "no lip-suck parameter"),
    two("mouthShrugLower", "MouthShrugLower", "AU17", P::mentalis_l, 0.5f, P::mentalis_r, 0.5f,
        "one shape for both sides: the mean of the two mentalis"),
    two("mouthShrugUpper", "MouthShrugUpper", "AU17", P::mentalis_l, 0.25f, P::mentalis_r, 0.25f,
        "the chin raiser pushes the upper lip a little (a quarter)"),
    one("mouthPressLeft", "MouthPressLeft", "AU24", P::orbicularis_oris_pressor, 1,
        "the pressor is one muscle for both sides"),
    one("mouthPressRight", "MouthPressRight", "AU24", P::orbicularis_oris_pressor, 1,
        "the pressor is one muscle for both sides"),
    one("mouthLowerDownLeft", "MouthLowerDownLeft", "AU16", P::depressor_labii_l, 1),
    one("mouthLowerDownRight", "MouthLowerDownRight", "AU16", P::depressor_labii_r, 1),
    two("mouthUpperUpLeft", "MouthUpperUpLeft", "AU10 + AU11", P::levator_labii_superioris_l, 1,
        P::zygomatic_minor_l, 0.3f, "zygomatic minor (AU11) deepens the nasolabial fold and lifts the lip a little"),
    two("mouthUpperUpRight", "MouthUpperUpRight", "AU10 + AU11", P::levator_labii_superioris_r, 1,
        P::zygomatic_minor_r, 0.3f, "zygomatic minor (AU11) deepens the nasolabial fold and lifts the lip a little"),
    three("browDownLeft", "BrowDownLeft", "AU4", P::corrugator_supercilii_l, 0.4f, P::depressor_supercilii_l, 0.4f,
          P::depressor_glabellae_l, 0.2f, "AU4 is the three brow lowerers together"),
    three("browDownRight", "BrowDownRight", "AU4", P::corrugator_supercilii_r, 0.4f, P::depressor_supercilii_r, 0.4f,
          P::depressor_glabellae_r, 0.2f, "AU4 is the three brow lowerers together"),
    two("browInnerUp", "BrowInnerUp", "AU1", P::frontalis_medialis_l, 0.5f, P::frontalis_medialis_r, 0.5f,
        "one shape for both sides: the mean"),
    one("browOuterUpLeft", "BrowOuterUpLeft", "AU2", P::frontalis_lateralis_l, 1),
    one("browOuterUpRight", "BrowOuterUpRight", "AU2", P::frontalis_lateralis_r, 1),
    none("cheekPuff", "CheekPuff", "AU34", "no cheek-puff parameter (the buccinator is not modelled)"),
    one("cheekSquintLeft", "CheekSquintLeft", "AU6", P::orbicularis_oculi_orbitalis_l, 1),
    one("cheekSquintRight", "CheekSquintRight", "AU6", P::orbicularis_oculi_orbitalis_r, 1),
    one("noseSneerLeft", "NoseSneerLeft", "AU9", P::levator_labii_nasi_l, 1),
    one("noseSneerRight", "NoseSneerRight", "AU9", P::levator_labii_nasi_r, 1),
    none("tongueOut", "TongueOut", "AU19", "mien has no tongue"),
}};

}  // namespace mien::exporter
