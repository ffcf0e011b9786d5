// One reader per tag. Each reads its element's attributes through its own
// table, reports every problem at the attribute or the tag, and adds what
// the tag asks for to the context (movements planned, utterances, config).
#pragma once
#include "element_reader.hpp"

namespace mien::script {

void read_config(const ElementReader& r, MarkupContext& context);          // config_tag.cpp
void read_movement(const ElementReader& r, MarkupContext& context);        // movement_tag.cpp
void read_emotion_display(const ElementReader& r, MarkupContext& context); // emotion_display_tag.cpp
void read_phoneme(const ElementReader& r, MarkupContext& context);         // phoneme_tag.cpp
void read_blink(const ElementReader& r, MarkupContext& context);           // blink_tag.cpp
void read_convsignal(const ElementReader& r, MarkupContext& context);      // convsignal_tag.cpp
void read_gaze(const ElementReader& r, MarkupContext& context);            // gaze_tag.cpp
void read_head(const ElementReader& r, MarkupContext& context);            // head_tag.cpp

}  // namespace mien::script
