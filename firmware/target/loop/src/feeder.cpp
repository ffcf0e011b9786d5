#include "mien/firmware/feeder.hpp"

namespace mien::firmware {

FeedResult Feeder::admit(EngineCore& engine) {
  FeedResult r;
  if (const SpeechCut* cut = source_->peek_cut(); cut != nullptr) {
    r.status = engine.cut_speech(*cut);
    if (!ok(r.status)) {
      r.failed_on_segment = true;
      r.failed_index = segments_;
      return r;
    }
    source_->take_cut();
  }
  for (const LipSegment* s = source_->peek_segment(); s != nullptr && s->start <= engine.lip_horizon();
       s = source_->peek_segment()) {
    r.status = engine.add_segment(*s);
    if (!ok(r.status)) {
      r.failed_index = segments_;
      r.failed_on_segment = true;
      return r;
    }
    source_->take_segment();
    ++segments_;
  }
  for (const MovementSpec* m = source_->peek_movement(); m != nullptr && m->start <= engine.next_head_tick();
       m = source_->peek_movement()) {
    r.status = engine.add_movement(*m);
    if (!ok(r.status)) {
      r.failed_index = movements_;
      return r;
    }
    source_->take_movement();
    ++movements_;
  }
  return r;
}

}  // namespace mien::firmware
