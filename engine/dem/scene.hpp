#pragma once
// A compiled scene: the constant part of a simulation, derived once from a
// SceneDesc. Compiling decides which effects the scene needs, so the contact
// kernel can be chosen once and a disabled effect costs nothing per contact.
#include <stdexcept>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "dem/scene_desc.hpp"
#include "dem/state.hpp"

namespace dem {

// A description that cannot be simulated (recoverable: the caller reports it).
class SceneError : public wheelsoil::BadPhysicsError {
 public:
  using wheelsoil::BadPhysicsError::BadPhysicsError;
};

// Effects the contact kernel and step loop need for this scene.
struct Effects {
  bool cohesion = false;             // some pair that can meet has kc > 0
  bool rolling = false;              // some pair that can meet has mu_r > 0
  bool restitution_damping = false;  // dashpots from a coefficient of restitution
  std::array<bool, 3> periodic{false, false, false};
  bool bodies = false;
  bool frozen = false;
  bool walls = false;
  bool gravity = false;
  bool sleeping = false;  // Numerics::sleeping.enabled

  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
  // e.g. "hertz tangential_history cohesion rolling periodic_xy bodies frozen gravity"
  std::string describe() const;
};

// Coefficients of one material pair, ready for the kernel.
struct PairCoefficients {
  double kn, kt;        // eq. 1, 3
  double damp_n, damp_t;  // cn, ct (paper form) or c(e) (restitution form)
  double mu_c, mu_r, kc;
};

struct Scene {
  // [particle] (same indexing as State): spheres occupy [0, sphere_count), members follow
  std::vector<double> radius;
  std::vector<double> mass;              // 0 for frozen spheres and body members
  std::vector<double> inv_mass;          // 0 likewise
  std::vector<double> inv_inertia;       // 1 / (0.4 m R^2), 0 likewise
  std::vector<int> material;
  // radius the overlap guard measures against: a body member's is infinite, since a
  // grain pressed into a wheel's sheet of overlapping members is judged by its own size
  std::vector<double> guard_radius;
  std::vector<int> body;                 // owning body, -1 for a sphere
  std::vector<int> source_index;         // index in SceneDesc::spheres, or member index in its body
  int sphere_count = 0;
  // the one material of every sphere (of every body member), or -1 when they differ: the
  // contact kernel then reads one pair's coefficients for a whole list
  int uniform_sphere_material = -1, uniform_member_material = -1;

  struct Body {
    std::string name;
    int member_begin = 0, member_end = 0;
    std::vector<Vec3> member_offsets;  // body frame, from the centre of mass
    double mass = 1.0;
    Vec3 principal_inertia = Vec3::Ones();  // body frame is the principal frame
    DofLocks locks;
    bool gravity = true;
    double reach = 0.0;  // largest |offset| + member radius
  };
  std::vector<Body> bodies;

  struct Wall {
    std::string name;
    Vec3 normal;
    int material;
    std::optional<PressureServo> servo;
  };
  std::vector<Wall> walls;

  int material_count = 0;
  std::vector<PairCoefficients> pairs;  // [a * material_count + b]
  std::vector<Material> materials;

  Effects effects;
  Box domain;
  Vec3 gravity = Vec3::Zero();
  Numerics numerics;
  double rayleigh_time = 0.0;     // of the smallest free particle
  double max_free_radius = 0.0;
  double max_member_radius = 0.0;

  int particle_count() const { return static_cast<int>(radius.size()); }
  // Frozen in the description (State::motion starts kFrozen): a sphere without mass.
  bool frozen_in_description(int i) const { return i < sphere_count && inv_mass[i] == 0.0; }
  // 1/m for m* as compiled: a sphere's own (0 when frozen), a member's body's. A retired
  // sphere's is 0 (State::contact_inv_mass).
  double compiled_contact_inv_mass(int i) const {
    return body[i] >= 0 ? 1.0 / bodies[body[i]].mass : inv_mass[i];
  }
  const PairCoefficients& pair(int a, int b) const { return pairs[a * material_count + b]; }
};

// Compiles a description into a scene and its initial state. Throws SceneError
// with a message naming the offending item and values.
struct CompiledScene {
  Scene scene;
  State state;
};
CompiledScene compile(const SceneDesc& desc);

}  // namespace dem
