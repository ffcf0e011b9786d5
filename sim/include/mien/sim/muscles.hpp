// The simulator's muscle geometry, read from data (sim/mesh/muscles.txt,
// compiled into the library; the format is described at the top of that
// file). Head units as in face_mesh.hpp.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "mien/sim/glm.hpp"

namespace mien::sim {

enum class LipFilter { both, upper, lower };

struct LinearMuscle {
  std::size_t param = 0;      // index into the 40 parameters
  glm::dvec3 attachment{};    // V1, on bone
  glm::dvec3 insertion{};     // V2, in the skin
  double omega_deg = 0;       // Ω: half-angle of the zone around V1V2
  double rs = 0, rf = 0;      // Rs, Rf as fractions of |V1V2|
  double k = 0;               // peak displacement at contraction 1, head units
  LipFilter lips = LipFilter::both;
};

struct Sphincter {
  std::size_t param = 0;
  glm::dvec3 centre{};
  double lx = 0, ly = 0;                     // ellipse radii
  double squeeze_x = 0, squeeze_y = 0;       // fraction of the offset from the centre removed at f = 1
  double push_z = 0;                         // forward displacement at f = 1, head units
};

struct JawRotation {
  std::size_t param = 0;
  glm::dvec3 pivot{};
  double angle_deg = 0;  // opening at contraction 1
  // The jaw's translation at contraction 1 (y, z; head units), after the
  // rotation: a wide opening also glides the condyles forward, so the chin
  // drops more and swings back less than a hinge about a fixed pivot.
  glm::dvec3 slide{};
};

struct EyelidMuscle {
  std::size_t param = 0;
  int eye = 0;             // 0 left, 1 right
  double upper_deg = 0;    // upper lid edge moves down by this at contraction 1
  double lower_deg = 0;    // lower lid edge moves up
};

// A line the skin folds into when a muscle contracts (forehead lines, the
// frown lines between the brows, crow's feet, the nose's wrinkles, the
// nasolabial fold): shading only, drawn on the skin vertices near a segment
// in the face's front view, which carry it as they move.
struct Crease {
  std::size_t param = 0;
  glm::dvec2 from{}, to{};  // the segment's ends (x, y), head units, rest pose
  double width = 0;         // half-width of the line, head units
  double depth = 0;         // fraction of the light taken at contraction 1 on the line
};

enum class Axis { yaw, pitch, roll };

struct GazeRotation {
  std::size_t param = 0;
  Axis axis = Axis::yaw;
  double angle_deg = 0;  // at parameter ±1
};

struct HeadRotation {
  std::size_t param = 0;
  Axis axis = Axis::yaw;
  double angle_deg = 0;
  glm::dvec3 pivot{};
};

struct MuscleSet {
  std::vector<LinearMuscle> linear;
  std::vector<Sphincter> sphincters;
  std::vector<JawRotation> jaws;
  std::vector<EyelidMuscle> eyelids;
  std::vector<Crease> creases;
  std::vector<GazeRotation> gaze;
  std::vector<HeadRotation> head;
};

// Parses the text of a muscle file. On a problem returns false and sets
// error to "NAME:LINE: error: ..." (name is what the message calls the file).
bool parse_muscles(std::string_view text, std::string_view name, MuscleSet& out, std::string& error);

// The text of sim/mesh/muscles.txt as compiled in.
std::string_view default_muscle_text();

// default_muscle_text() parsed (once); a broken file is a build defect:
// the tests parse it, and this aborts with the message.
const MuscleSet& default_muscles();

}  // namespace mien::sim
