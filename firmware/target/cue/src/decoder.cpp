#include "mien/cue/decoder.hpp"

#include "mien/engine/result.hpp"
#include "mien/cue/crc32.hpp"

namespace mien::cue {
namespace {

bool all_zero(const std::uint8_t* p, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (p[i] != 0) return false;
  return true;
}

}  // namespace

const char* cue_status_message(CueStatus s) {
  switch (s) {
    case CueStatus::ok: return "ok";
    case CueStatus::truncated: return "truncated: the file is shorter than its header says";
    case CueStatus::oversized: return "oversized: the file is longer than its header says";
    case CueStatus::bad_magic: return "not a mien cue (no MCUE magic)";
    case CueStatus::wrong_version: return "a cue format version this mien does not read (it reads version 1)";
    case CueStatus::header_corrupt: return "corrupt header: its CRC-32 does not match or its sections do not add up";
    case CueStatus::payload_corrupt: return "corrupt payload: its CRC-32 does not match";
    case CueStatus::bad_config: return "a configuration value is out of range";
    case CueStatus::bad_movement: return "a movement record is out of range or out of order";
    case CueStatus::bad_segment: return "a phoneme segment record is out of range or out of order";
    case CueStatus::exceeds_board: return "the cue needs more movements, segments or lookahead than this board holds";
  }
  return "unknown cue status";
}

CueStatus Cue::open(const std::uint8_t* data, std::size_t size, const Capacities& board) {
  opened_ = false;
  data_ = nullptr;
  if (data == nullptr || size < kHeaderSize) return fail(CueStatus::truncated, size);
  for (std::size_t i = 0; i < 4; ++i)
    if (data[i] != kMagic[i]) return fail(CueStatus::bad_magic, i);
  data_ = data;
  MIEN_TRY(read_header(size, board));
  const std::uint8_t* payload = data + kHeaderSize;
  if (crc32(payload, payload_size_) != read_u32(data + header::payload_crc))
    return fail(CueStatus::payload_corrupt, header::payload_crc);
  MIEN_TRY(read_config(payload, config_size_, kHeaderSize));
  movements_ = payload + config_size_;
  segments_ = movements_ + movements_size_;
  MIEN_TRY(check_movements(movements_, movements_size_, kHeaderSize + config_size_));
  MIEN_TRY(check_segments(segments_, segments_size_, kHeaderSize + config_size_ + movements_size_));
  error_offset_ = 0;
  opened_ = true;
  return CueStatus::ok;
}

CueStatus Cue::read_header(std::size_t size, const Capacities& board) {
  const std::uint8_t* h = data_;
  if (read_u16(h + header::version) != kVersion) return fail(CueStatus::wrong_version, header::version);
  if (crc32(h, header::header_crc) != read_u32(h + header::header_crc))
    return fail(CueStatus::header_corrupt, header::header_crc);
  if (read_u16(h + header::header_size) != kHeaderSize || !all_zero(h + header::reserved, header::header_crc - header::reserved))
    return fail(CueStatus::header_corrupt, header::header_size);
  payload_size_ = read_u32(h + header::payload_size);
  if (size - kHeaderSize < payload_size_) return fail(CueStatus::truncated, size);
  if (size - kHeaderSize > payload_size_) return fail(CueStatus::oversized, kHeaderSize + payload_size_);
  config_size_ = read_u32(h + header::config_size);
  movements_size_ = read_u32(h + header::movements_size);
  segments_size_ = read_u32(h + header::segments_size);
  // Each size is at most payload_size_, so the sum cannot overflow size_t.
  if (config_size_ > payload_size_ || movements_size_ > payload_size_ || segments_size_ > payload_size_ ||
      config_size_ + movements_size_ + segments_size_ != payload_size_)
    return fail(CueStatus::header_corrupt, header::config_size);
  movement_count_ = read_u32(h + header::movement_count);
  segment_count_ = read_u32(h + header::segment_count);
  last_tick_ = read_i32(h + header::last_tick);
  if (last_tick_ < 0) return fail(CueStatus::header_corrupt, header::last_tick);
  need_slots_ = read_u16(h + header::need_slots);
  need_segments_ = read_u16(h + header::need_segments);
  need_lookahead_ = read_u16(h + header::need_lookahead);
  if (need_slots_ > board.slots_per_channel) return fail(CueStatus::exceeds_board, header::need_slots);
  if (need_segments_ > board.segment_capacity) return fail(CueStatus::exceeds_board, header::need_segments);
  if (need_lookahead_ + 1 > board.lookahead_capacity) return fail(CueStatus::exceeds_board, header::need_lookahead);
  return CueStatus::ok;
}

CueStatus Cue::read_config(const std::uint8_t* c, std::size_t size, std::size_t at) {
  if (size < config::conflicts) return fail(CueStatus::header_corrupt, header::config_size);
  const std::size_t pairs = c[config::conflict_count];
  if (size != config::size(pairs) || pairs > kMaxConflictPairs) return fail(CueStatus::bad_config, at + config::conflict_count);
  EngineConfig cfg;
  cfg.tick_hz = read_u16(c + config::tick_hz);
  if (cfg.tick_hz < kMinTickHz || cfg.tick_hz > kMaxTickHz) return fail(CueStatus::bad_config, at + config::tick_hz);
  cfg.threshold = read_i16(c + config::threshold);
  if (cfg.threshold <= 0 || cfg.threshold >= kOne) return fail(CueStatus::bad_config, at + config::threshold);
  flags_ = read_u32(c + config::flags);
  if ((flags_ & ~kKnownFlags) != 0) return fail(CueStatus::bad_config, at + config::flags);
  cfg.resolution = (flags_ & kFlagGradedResolution) != 0 ? Resolution::graded : Resolution::paper;
  cfg.vor = (flags_ & kFlagVor) != 0;
  cfg.seed = read_u64(c + config::seed);
  std::uint32_t seen = 0;
  for (std::size_t i = 0; i < kChannelCount; ++i) {
    const std::uint8_t ch = c[config::priority + i];
    if (ch >= kChannelCount || (seen & (1u << ch)) != 0) return fail(CueStatus::bad_config, at + config::priority + i);
    seen |= 1u << ch;
    cfg.priority[i] = static_cast<Channel>(ch);
  }
  if (c[config::visemes] != 0) return fail(CueStatus::bad_config, at + config::visemes);
  cfg.visemes = &kDefaultVisemes;
  std::size_t lookahead = 0;
  for (std::size_t p = 0; p < kParamCount; ++p) {
    const std::uint32_t on = read_u32(c + config::dmin_onset + 4 * p);
    const std::uint32_t off = read_u32(c + config::dmin_offset + 4 * p);
    if (on > static_cast<std::uint32_t>(kMaxDurationTicks)) return fail(CueStatus::bad_config, at + config::dmin_onset + 4 * p);
    if (off > need_lookahead_) return fail(CueStatus::bad_config, at + config::dmin_offset + 4 * p);
    if (off > lookahead) lookahead = off;
    cfg.dmin_onset[p] = static_cast<Tick>(on);
    cfg.dmin_offset[p] = static_cast<Tick>(off);
  }
  if (lookahead != need_lookahead_) return fail(CueStatus::bad_config, at + config::dmin_offset);
  for (std::size_t i = 0; i < pairs; ++i) {
    const std::uint8_t a = c[config::conflicts + 2 * i];
    const std::uint8_t b = c[config::conflicts + 2 * i + 1];
    if (a < 1 || a > 19 || b < 1 || b > 19 || a == b) return fail(CueStatus::bad_config, at + config::conflicts + 2 * i);
    conflict_pairs_[i] = MusclePair{a, b};
  }
  if (!all_zero(c + config::conflicts + 2 * pairs, config::reserved_size))
    return fail(CueStatus::bad_config, at + config::conflicts + 2 * pairs);
  cfg.conflicts = ConflictTable{conflict_pairs_.data(), pairs};
  config_ = cfg;
  return CueStatus::ok;
}

CueStatus Cue::check_movements(const std::uint8_t* p, std::size_t size, std::size_t at) {
  std::size_t offset = 0;
  Tick previous_start = 0;
  for (std::size_t i = 0; i < movement_count_; ++i) {
    const std::size_t here = at + offset;
    if (size - offset < movement::fixed_size) return fail(CueStatus::bad_movement, here);
    const std::uint8_t* m = p + offset;
    const std::size_t n = m[movement::target_count];
    if (m[movement::channel] >= kChannelCount) return fail(CueStatus::bad_movement, here + movement::channel);
    if (n > kParamCount || size - offset - movement::fixed_size < n * movement::target_size)
      return fail(CueStatus::bad_movement, here + movement::target_count);
    const std::int64_t start = read_i32(m + movement::start), end = read_i32(m + movement::end);
    const std::int64_t onset = read_i32(m + movement::onset), release = read_i32(m + movement::offset);
    if (start < previous_start) return fail(CueStatus::bad_movement, here + movement::start);
    if (end <= start || end - start > kMaxDurationTicks || onset < 0 || release < 0 || onset + release > end - start)
      return fail(CueStatus::bad_movement, here + movement::end);
    previous_start = static_cast<Tick>(start);
    std::size_t previous_param = 0;
    for (std::size_t t = 0; t < n; ++t) {
      const std::uint8_t* target = m + movement::targets + t * movement::target_size;
      const std::size_t param = target[0];
      const std::int32_t value = read_i16(target + 1);
      const bool in_range = value <= kOne && value >= (is_signed(param) ? -kOne : 0);
      if (param >= kParamCount || (t > 0 && param <= previous_param) || !in_range)
        return fail(CueStatus::bad_movement, here + movement::targets + t * movement::target_size);
      previous_param = param;
    }
    offset += movement::fixed_size + n * movement::target_size;
  }
  if (offset != size) return fail(CueStatus::bad_movement, at + offset);
  return CueStatus::ok;
}

CueStatus Cue::check_segments(const std::uint8_t* p, std::size_t size, std::size_t at) {
  if (size / segment::size != segment_count_ || size % segment::size != 0) return fail(CueStatus::bad_segment, at);
  std::int32_t previous_end = 0;
  for (std::size_t i = 0; i < segment_count_; ++i) {
    const std::uint8_t* s = p + i * segment::size;
    const std::size_t here = at + i * segment::size;
    const std::int32_t start = read_i32(s + segment::start), end = read_i32(s + segment::end);
    if (start < previous_end || start < 0) return fail(CueStatus::bad_segment, here + segment::start);
    if (end <= start || end > kMaxLipTick * 256) return fail(CueStatus::bad_segment, here + segment::end);
    if (s[segment::viseme] >= kVisemeCount) return fail(CueStatus::bad_segment, here + segment::viseme);
    if ((s[segment::flags] & ~1u) != 0) return fail(CueStatus::bad_segment, here + segment::flags);
    previous_end = end;
  }
  return CueStatus::ok;
}

std::size_t decode_movement(const std::uint8_t* m, MovementSpec& out) {
  out = MovementSpec{};
  out.channel = static_cast<Channel>(m[movement::channel]);
  out.start = read_i32(m + movement::start);
  out.end = read_i32(m + movement::end);
  out.onset = read_i32(m + movement::onset);
  out.offset = read_i32(m + movement::offset);
  const std::size_t n = m[movement::target_count];
  for (std::size_t t = 0; t < n; ++t) {
    const std::uint8_t* target = m + movement::targets + t * movement::target_size;
    out.target[target[0]] = read_i16(target + 1);
  }
  return movement::fixed_size + n * movement::target_size;
}

void decode_segment(const std::uint8_t* s, LipSegment& out) {
  out.start = read_i32(s + segment::start);
  out.end = read_i32(s + segment::end);
  out.viseme = static_cast<Viseme>(s[segment::viseme]);
  out.reduced = (s[segment::flags] & 1u) != 0;
  out.utterance = read_u16(s + segment::utterance);
}

const MovementSpec* CueSource::peek_movement() {
  if (!cue_->opened_ || movement_index_ >= cue_->movement_count_) return nullptr;
  if (movement_bytes_ == 0) movement_bytes_ = decode_movement(cue_->movements_ + movement_offset_, movement_);
  return &movement_;
}

void CueSource::take_movement() {
  if (peek_movement() == nullptr) return;
  movement_offset_ += movement_bytes_;
  movement_bytes_ = 0;
  ++movement_index_;
}

const LipSegment* CueSource::peek_segment() {
  if (!cue_->opened_ || segment_index_ >= cue_->segment_count_) return nullptr;
  if (!segment_decoded_) {
    decode_segment(cue_->segments_ + segment_index_ * segment::size, segment_);
    segment_decoded_ = true;
  }
  return &segment_;
}

void CueSource::take_segment() {
  if (peek_segment() == nullptr) return;
  segment_decoded_ = false;
  ++segment_index_;
}

}  // namespace mien::cue
