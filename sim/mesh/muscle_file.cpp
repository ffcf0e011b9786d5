// Reads the muscle file format of sim/mesh/muscles.txt: one muscle per
// line, `kind NAME [pair] key values...`; # starts a comment.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <string_view>

#include "mien/engine/limits.hpp"
#include "mien/engine/params.hpp"
#include "mien/sim/muscles.hpp"

namespace mien::sim {
namespace {

bool param_index(const std::string& name, std::size_t& out) {
  for (std::size_t p = 0; p < kParamCount; ++p) {
    if (name == kParamInfo[p].name) {
      out = p;
      return true;
    }
  }
  return false;
}

// The key/value part of a line: every key once, each with its arity.
class Fields {
 public:
  bool read(std::istringstream& in, std::string& error) {
    std::string key;
    while (in >> key) {
      const int arity = arity_of(key);
      if (arity == 0) {
        error = "unknown key '" + key + "'";
        return false;
      }
      Value v;
      v.key = key;
      for (int i = 0; i < arity; ++i) {
        std::string word;
        if (!(in >> word)) {
          error = "'" + key + "' needs " + std::to_string(arity) + " value(s)";
          return false;
        }
        v.words.push_back(word);
      }
      values_.push_back(v);
    }
    return true;
  }

  bool has(const char* key) const { return find(key) != nullptr; }

  bool number(const char* key, std::size_t i, double& out, std::string& error) const {
    const Value* v = find(key);
    if (v == nullptr) {
      error = std::string("missing '") + key + "'";
      return false;
    }
    const std::string& w = v->words[i];
    char* end = nullptr;
    out = std::strtod(w.c_str(), &end);
    if (end == w.c_str() || *end != '\0') {
      error = std::string("'") + key + "' needs a number, not '" + w + "'";
      return false;
    }
    return true;
  }

  bool vec(const char* key, glm::dvec3& out, std::string& error) const {
    return number(key, 0, out.x, error) && number(key, 1, out.y, error) && number(key, 2, out.z, error);
  }

  std::string word(const char* key) const {
    const Value* v = find(key);
    return v == nullptr ? std::string() : v->words[0];
  }

 private:
  struct Value {
    std::string key;
    std::vector<std::string> words;
  };

  static int arity_of(const std::string& key) {
    static const struct {
      const char* key;
      int arity;
    } kKeys[] = {{"attach", 3}, {"insert", 3}, {"omega", 1}, {"rs", 1},     {"rf", 1},     {"k", 1},
                 {"lips", 1},   {"centre", 3}, {"radii", 2}, {"squeeze", 2}, {"push", 1},  {"pivot", 3},
                 {"angle", 1},  {"upper", 1},  {"lower", 1}, {"axis", 1},  {"from", 2},   {"to", 2},
                 {"width", 1},  {"depth", 1},  {"slide", 2}};
    for (const auto& k : kKeys)
      if (key == k.key) return k.arity;
    return 0;
  }

  const Value* find(const char* key) const {
    for (const auto& v : values_)
      if (v.key == key) return &v;
    return nullptr;
  }

  std::vector<Value> values_;
};

bool parse_axis(const std::string& word, Axis& out) {
  if (word == "yaw") out = Axis::yaw;
  else if (word == "pitch") out = Axis::pitch;
  else if (word == "roll") out = Axis::roll;
  else return false;
  return true;
}

glm::dvec3 mirrored(glm::dvec3 v) { return {-v.x, v.y, v.z}; }

bool parse_crease(const Fields& f, std::size_t param, int side, MuscleSet& out, std::string& error) {
  Crease c;
  c.param = param;
  if (!f.number("from", 0, c.from.x, error) || !f.number("from", 1, c.from.y, error) ||
      !f.number("to", 0, c.to.x, error) || !f.number("to", 1, c.to.y, error) || !f.number("width", 0, c.width, error) ||
      !f.number("depth", 0, c.depth, error))
    return false;
  if (!(c.width > 0 && c.depth > 0 && c.depth < 1)) {
    error = "needs width > 0 and 0 < depth < 1";
    return false;
  }
  if (side == 1) {
    c.from.x = -c.from.x;
    c.to.x = -c.to.x;
  }
  out.creases.push_back(c);
  return true;
}

// One line after its kind and name; appends to out.
bool parse_entry(const std::string& kind, const std::string& base, bool pair, const Fields& f, MuscleSet& out,
                 std::string& error) {
  const int copies = pair ? 2 : 1;
  for (int side = 0; side < copies; ++side) {
    const std::string name = pair ? base + (side == 0 ? "_l" : "_r") : base;
    std::size_t param = 0;
    if (!param_index(name, param)) {
      error = "'" + name + "' is not one of the 40 parameters";
      return false;
    }
    if (kind == "linear") {
      LinearMuscle m;
      m.param = param;
      if (!f.vec("attach", m.attachment, error) || !f.vec("insert", m.insertion, error) ||
          !f.number("omega", 0, m.omega_deg, error) || !f.number("rs", 0, m.rs, error) ||
          !f.number("rf", 0, m.rf, error) || !f.number("k", 0, m.k, error))
        return false;
      if (!(m.rs > 0 && m.rf > m.rs && m.omega_deg > 0 && m.omega_deg < 90)) {
        error = "needs 0 < rs < rf and 0 < omega < 90";
        return false;
      }
      const std::string lips = f.word("lips");
      if (lips == "upper") m.lips = LipFilter::upper;
      else if (lips == "lower") m.lips = LipFilter::lower;
      else if (lips.empty() || lips == "both") m.lips = LipFilter::both;
      else {
        error = "lips must be upper, lower or both, not '" + lips + "'";
        return false;
      }
      if (side == 1) {
        m.attachment = mirrored(m.attachment);
        m.insertion = mirrored(m.insertion);
      }
      out.linear.push_back(m);
    } else if (kind == "sphincter") {
      Sphincter s;
      s.param = param;
      if (!f.vec("centre", s.centre, error) || !f.number("radii", 0, s.lx, error) || !f.number("radii", 1, s.ly, error) ||
          !f.number("squeeze", 0, s.squeeze_x, error) || !f.number("squeeze", 1, s.squeeze_y, error) ||
          !f.number("push", 0, s.push_z, error))
        return false;
      if (!(s.lx > 0 && s.ly > 0)) {
        error = "radii must be positive";
        return false;
      }
      out.sphincters.push_back(s);
    } else if (kind == "jaw") {
      JawRotation j;
      j.param = param;
      if (!f.vec("pivot", j.pivot, error) || !f.number("angle", 0, j.angle_deg, error)) return false;
      if (f.has("slide") && (!f.number("slide", 0, j.slide.y, error) || !f.number("slide", 1, j.slide.z, error)))
        return false;
      out.jaws.push_back(j);
    } else if (kind == "eyelid") {
      EyelidMuscle e;
      e.param = param;
      e.eye = side;
      if (!pair) {
        error = "eyelid muscles come in pairs (add 'pair')";
        return false;
      }
      if (!f.number("upper", 0, e.upper_deg, error) || !f.number("lower", 0, e.lower_deg, error)) return false;
      out.eyelids.push_back(e);
    } else if (kind == "crease") {
      if (!parse_crease(f, param, side, out, error)) return false;
    } else if (kind == "gaze" || kind == "head") {
      Axis axis{};
      if (!parse_axis(f.word("axis"), axis)) {
        error = "axis must be yaw, pitch or roll";
        return false;
      }
      // One angle scale for the simulator, the generators, the boards and
      // the exporters: engine/limits.hpp's degrees per unit, never the file's.
      if (f.has("angle")) {
        error = "'" + kind + "' takes no angle: the degrees per unit are engine/limits.hpp's";
        return false;
      }
      const double angle = degrees_per_unit(static_cast<Param>(param));
      if (angle == 0) {
        error = "'" + kind + "' needs an eye or head parameter";
        return false;
      }
      if (kind == "gaze") {
        out.gaze.push_back(GazeRotation{param, axis, angle});
      } else {
        HeadRotation h{param, axis, angle, {}};
        if (!f.vec("pivot", h.pivot, error)) return false;
        out.head.push_back(h);
      }
    } else {
      error = "unknown kind '" + kind + "' (linear, sphincter, jaw, eyelid, crease, gaze, head)";
      return false;
    }
  }
  return true;
}

}  // namespace

bool parse_muscles(std::string_view text, std::string_view name, MuscleSet& out, std::string& error) {
  out = MuscleSet{};
  std::istringstream lines{std::string(text)};
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    std::istringstream in(line);
    std::string kind, base;
    if (!(in >> kind)) continue;
    std::string problem;
    bool pair = false;
    if (!(in >> base)) {
      problem = "'" + kind + "' needs a parameter name";
    } else {
      const auto mark = in.tellg();
      std::string word;
      if (in >> word && word == "pair") {
        pair = true;
      } else {
        in.clear();
        in.seekg(mark);
      }
      Fields fields;
      if (fields.read(in, problem)) parse_entry(kind, base, pair, fields, out, problem);
    }
    if (!problem.empty()) {
      error = std::string(name) + ":" + std::to_string(number) + ": error: " + problem;
      return false;
    }
  }
  return true;
}

const MuscleSet& default_muscles() {
  static const MuscleSet set = [] {
    MuscleSet s;
    std::string error;
    if (!parse_muscles(default_muscle_text(), "sim/mesh/muscles.txt", s, error)) {
      std::fprintf(stderr, "mien: internal error: %s\n", error.c_str());
      std::abort();
    }
    return s;
  }();
  return set;
}

}  // namespace mien::sim
