#include "mien/engine/channel.hpp"
#include "mien/engine/params.hpp"
#include "mien/engine/status.hpp"

namespace mien {

const ParamInfo kParamInfo[kParamCount] = {
    {"zygomatic_major_l", 1, Side::left},
    {"zygomatic_major_r", 1, Side::right},
    {"zygomatic_minor_l", 2, Side::left},
    {"zygomatic_minor_r", 2, Side::right},
    {"triangularis_l", 3, Side::left},
    {"triangularis_r", 3, Side::right},
    {"risorius_l", 4, Side::left},
    {"risorius_r", 4, Side::right},
    {"depressor_labii_l", 5, Side::left},
    {"depressor_labii_r", 5, Side::right},
    {"mentalis_l", 6, Side::left},
    {"mentalis_r", 6, Side::right},
    {"orbicularis_oris_funneler", 7, Side::none},
    {"orbicularis_oris_pressor", 8, Side::none},
    {"frontalis_medialis_l", 9, Side::left},
    {"frontalis_medialis_r", 9, Side::right},
    {"frontalis_lateralis_l", 10, Side::left},
    {"frontalis_lateralis_r", 10, Side::right},
    {"levator_labii_nasi_l", 11, Side::left},
    {"levator_labii_nasi_r", 11, Side::right},
    {"levator_labii_superioris_l", 12, Side::left},
    {"levator_labii_superioris_r", 12, Side::right},
    {"depressor_supercilii_l", 13, Side::left},
    {"depressor_supercilii_r", 13, Side::right},
    {"corrugator_supercilii_l", 14, Side::left},
    {"corrugator_supercilii_r", 14, Side::right},
    {"depressor_glabellae_l", 15, Side::left},
    {"depressor_glabellae_r", 15, Side::right},
    {"levator_palpebrae_superioris_l", 16, Side::left},
    {"levator_palpebrae_superioris_r", 16, Side::right},
    {"orbicularis_oculi_palpebralis_l", 17, Side::left},
    {"orbicularis_oculi_palpebralis_r", 17, Side::right},
    {"orbicularis_oculi_orbitalis_l", 18, Side::left},
    {"orbicularis_oculi_orbitalis_r", 18, Side::right},
    {"masseter", 19, Side::none},
    {"eye_yaw", 0, Side::none},
    {"eye_pitch", 0, Side::none},
    {"head_pitch", 0, Side::none},
    {"head_yaw", 0, Side::none},
    {"head_roll", 0, Side::none},
};

const char* const kChannelNames[kChannelCount] = {"manipulator", "speech", "conversational",
                                                  "emotion",     "gaze",   "head"};

const char* status_name(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::invalid_config: return "invalid configuration";
    case Status::invalid_movement: return "invalid movement";
    case Status::out_of_order: return "movement out of order";
    case Status::nested_movement: return "movement nested inside the previous one";
    case Status::late_movement: return "movement added after its start was planned";
    case Status::capacity_exceeded: return "capacity exceeded";
    case Status::ring_full: return "frame ring full";
    case Status::not_configured: return "engine not configured";
  }
  return "unknown status";
}

}  // namespace mien
