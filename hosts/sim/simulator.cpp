// The grasp sequence in MuJoCo: approach, close, lift, hold (docs/execution.md, "Sequence").
#include <algorithm>
#include <cmath>
#include <cstring>
#include <ctime>
#include <mutex>
#include <stdexcept>

#include <mujoco/mujoco.h>

#include "primgrasp/error.h"
#include "sim.h"

namespace primgrasp::sim {
namespace {

constexpr double kFingerGoalPast = 0.05;  // m, how far past closed the finger servos aim

// MuJoCo's fatal errors and warnings: an error becomes an exception instead of exit(); a
// warning is counted in mjData::warning, which the sequence reads.
void mujoco_error(const char* msg) {
  throw std::runtime_error(std::string("MuJoCo: ") + msg);
}
void mujoco_warning(const char*) {}
void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = mujoco_error;
    mju_user_warning = mujoco_warning;
  });
}

double thread_cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

mjModel* compile(const std::string& xml) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* name = "primgrasp_scene.xml";
  if (mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(xml.size())) != 0) {
    mj_deleteVFS(&vfs);
    throw std::runtime_error("MuJoCo: cannot allocate the model file");
  }
  const int i = mj_findFileVFS(&vfs, name);
  std::memcpy(vfs.filedata[i], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, &vfs, error, sizeof error);
  mj_deleteVFS(&vfs);
  if (m == nullptr)
    throw std::runtime_error(std::string("MuJoCo cannot compile the scene: ") + error);
  return m;
}

Eigen::Vector3d vec(const mjtNum* p) {
  return {p[0], p[1], p[2]};
}
Eigen::Matrix3d mat(const mjtNum* p) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = p[3 * r + c];
  return R;
}

}  // namespace

const char* to_string(Cause cause) {
  switch (cause) {
    case Cause::kNone:
      return "none";
    case Cause::kApproachCollision:
      return "approach_collision";
    case Cause::kWiderThanOmega:
      return "wider_than_omega";
    case Cause::kEmptyAtClosing:
      return "empty_at_closing";
    case Cause::kSlippedDuringLift:
      return "slipped_during_lift";
    case Cause::kDroppedDuringHold:
      return "dropped_during_hold";
    case Cause::kSimulationError:
      return "simulation_error";
  }
  return "none";
}

struct Simulator::Impl {
  ExecuteOptions options;
  HandVolume hand;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int table_geom = -1, palm_geom = -1, finger_geom[2] = {-1, -1};
  int hand_body = -1;
  int slide_qpos[3] = {0, 0, 0}, slide_dof[3] = {0, 0, 0}, finger_qpos[2] = {0, 0};
  int act_slide[3] = {0, 1, 2}, act_finger[2] = {3, 4};
  double hand_weight = 0.0;         // N, compensated on the z slide
  std::vector<int> object_of;       // per geom: the scene object id, -1 table, -2 hand
  std::vector<int> body_of_object;  // object id -> body id (-1: none)

  ~Impl() {
    if (hold_start) mj_deleteData(hold_start);
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }

  void build(const SimScene& scene) {
    install_handlers();
    m = compile(scene_mjcf(scene, hand, options));
    d = mj_makeData(m);
    index_model(scene);
    set_masses(scene);
  }

  void index_model(const SimScene& scene) {
    table_geom = mj_name2id(m, mjOBJ_GEOM, "table");
    palm_geom = mj_name2id(m, mjOBJ_GEOM, "palm");
    finger_geom[0] = mj_name2id(m, mjOBJ_GEOM, "finger0");
    finger_geom[1] = mj_name2id(m, mjOBJ_GEOM, "finger1");
    hand_body = mj_name2id(m, mjOBJ_BODY, "hand");
    const char* slides[3] = {"hx", "hy", "hz"};
    for (int k = 0; k < 3; ++k) {
      const int j = mj_name2id(m, mjOBJ_JOINT, slides[k]);
      slide_qpos[k] = m->jnt_qposadr[j];
      slide_dof[k] = m->jnt_dofadr[j];
    }
    finger_qpos[0] = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "j0")];
    finger_qpos[1] = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "j1")];
    int max_id = -1;
    for (const SimObject& o : scene.objects) max_id = std::max(max_id, o.id);
    body_of_object.assign(static_cast<std::size_t>(max_id + 1), -1);
    for (const SimObject& o : scene.objects) {
      body_of_object[static_cast<std::size_t>(o.id)] =
          mj_name2id(m, mjOBJ_BODY, ("o" + std::to_string(o.id)).c_str());
    }
    object_of.assign(static_cast<std::size_t>(m->ngeom), -2);
    object_of[static_cast<std::size_t>(table_geom)] = -1;
    object_of[static_cast<std::size_t>(mj_name2id(m, mjOBJ_GEOM, "table_plane"))] = -1;
    for (const SimObject& o : scene.objects) {
      const int b = body_of_object[static_cast<std::size_t>(o.id)];
      for (int g = 0; g < m->ngeom; ++g) {
        if (m->geom_bodyid[g] == b) object_of[static_cast<std::size_t>(g)] = o.id;
      }
    }
  }

  // Each object's mass and inertia scaled to its SimObject::mass (MuJoCo computed them from the
  // geoms at a uniform density); the hand's weight for the gravity compensation.
  void set_masses(const SimScene& scene) {
    for (const SimObject& o : scene.objects) {
      const int b = body_of_object[static_cast<std::size_t>(o.id)];
      const double s = o.mass / m->body_mass[b];
      m->body_mass[b] = o.mass;
      for (int k = 0; k < 3; ++k) m->body_inertia[3 * b + k] *= s;
    }
    mj_setConst(m, d);
    const int carriage = mj_name2id(m, mjOBJ_BODY, "carriage");
    hand_weight = m->body_subtreemass[carriage] * -m->opt.gravity[2];
  }

  bool is_hand(int g) const { return object_of[static_cast<std::size_t>(g)] == -2; }

  // Omega: the distance between the open fingers' inner faces.
  double opening() const { return hand_opening(hand); }

  // Each finger's joint position at the grasp's pre-shape (docs/robots.md, "Pre-shape"): the
  // fingers open to the object's width plus the clearance, Omega for an unknown width.
  double preshape = 0.0;  // m from the open limit, of the last reset

  // The initial state with the hand at `pose` (world), fingers pre-shaped for the grasp.
  void reset(const Grasp& grasp, const Eigen::Matrix4d& pose) {
    const Eigen::Quaterniond q(Eigen::Matrix3d(grasp.pose.topLeftCorner<3, 3>()));
    m->body_quat[4 * hand_body + 0] = q.w();
    m->body_quat[4 * hand_body + 1] = q.x();
    m->body_quat[4 * hand_body + 2] = q.y();
    m->body_quat[4 * hand_body + 3] = q.z();
    mj_resetData(m, d);
    steps = 0;
    for (int k = 0; k < 3; ++k) {
      d->qpos[slide_qpos[k]] = pose(k, 3);
      d->ctrl[act_slide[k]] = pose(k, 3);
    }
    preshape = 0.5 * (opening() - pre_shape_opening(hand, grasp.object_width));
    for (int f = 0; f < 2; ++f) {
      d->qpos[finger_qpos[f]] = preshape;
      // Fully open: held against the joint limit; pre-shaped: held there by the servo.
      d->ctrl[act_finger[f]] = preshape > 0 ? preshape : -kFingerGoalPast;
    }
    mj_forward(m, d);
    // The initial state is placed, not simulated: MuJoCo's warnings count from the first step.
    clear_warnings();
  }

  int steps = 0;  // since the last reset
  void step() {
    ++steps;
    d->qfrc_applied[slide_dof[2]] = hand_weight;
    mj_step(m, d);
    for (const Frozen& f : frozen) {  // held where they rest
      std::copy(f.qpos.begin(), f.qpos.end(), d->qpos + f.qpos_adr);
      std::fill(d->qvel + f.dof_adr, d->qvel + f.dof_adr + 6, 0.0);
    }
  }

  // During the hold the objects other than the target stay where they rest, their contacts
  // off, so that the 60 s do not cost more in a larger scene (docs/execution.md, "Sequence").
  struct Frozen {
    int qpos_adr = 0, dof_adr = 0;
    std::vector<mjtNum> qpos;
  };
  std::vector<Frozen> frozen;
  std::vector<std::pair<int, int>> saved_contact;  // per geom: contype, conaffinity

  void freeze_others(int target) {
    saved_contact.resize(static_cast<std::size_t>(m->ngeom));
    for (int g = 0; g < m->ngeom; ++g) {
      saved_contact[static_cast<std::size_t>(g)] = {m->geom_contype[g], m->geom_conaffinity[g]};
      const int owner = object_of[static_cast<std::size_t>(g)];
      if (owner >= 0 && owner != target) m->geom_contype[g] = m->geom_conaffinity[g] = 0;
    }
    for (std::size_t id = 0; id < body_of_object.size(); ++id) {
      const int b = body_of_object[id];
      if (b < 0 || static_cast<int>(id) == target) continue;
      const int j = m->body_jntadr[b];
      Frozen f;
      f.qpos_adr = m->jnt_qposadr[j];
      f.dof_adr = m->jnt_dofadr[j];
      f.qpos.assign(d->qpos + f.qpos_adr, d->qpos + f.qpos_adr + 7);
      frozen.push_back(std::move(f));
    }
  }
  void thaw() {
    for (std::size_t g = 0; g < saved_contact.size(); ++g) {
      m->geom_contype[g] = saved_contact[g].first;
      m->geom_conaffinity[g] = saved_contact[g].second;
    }
    saved_contact.clear();
    frozen.clear();
  }

  Eigen::Vector3d hand_position() const {
    return {d->qpos[slide_qpos[0]], d->qpos[slide_qpos[1]], d->qpos[slide_qpos[2]]};
  }

  // A contact of the hand with the table or another object than `target`: its name, else "".
  std::string foreign_contact(int target) const {
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (c.dist > 0) continue;
      const bool h1 = is_hand(c.geom1), h2 = is_hand(c.geom2);
      if (h1 == h2) continue;
      const int other = object_of[static_cast<std::size_t>(h1 ? c.geom2 : c.geom1)];
      if (other == target) continue;
      return other == -1 ? "table" : "object " + std::to_string(other);
    }
    return "";
  }

  // Does finger f touch the target?
  bool finger_touches(int f, int target) const {
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (c.dist > 0) continue;
      const int g = c.geom1 == finger_geom[f] ? c.geom2 : c.geom2 == finger_geom[f] ? c.geom1 : -1;
      if (g >= 0 && object_of[static_cast<std::size_t>(g)] == target) return true;
    }
    return false;
  }

  // The target's lowest point above the table (z = 0), from its geoms' poses.
  double lowest_point(int target) const {
    double low = 1e300;
    for (int g = 0; g < m->ngeom; ++g) {
      if (object_of[static_cast<std::size_t>(g)] != target) continue;
      const Eigen::Vector3d p = vec(d->geom_xpos + 3 * g);
      const Eigen::Matrix3d R = mat(d->geom_xmat + 9 * g);
      const mjtNum* s = m->geom_size + 3 * g;
      const Eigen::Vector3d zrow = R.row(2);
      switch (m->geom_type[g]) {
        case mjGEOM_BOX:
          low = std::min(
              low, p.z() - (zrow.cwiseAbs().array() * Eigen::Array3d(s[0], s[1], s[2])).sum());
          break;
        case mjGEOM_SPHERE:
          low = std::min(low, p.z() - s[0]);
          break;
        case mjGEOM_CAPSULE:
          low = std::min(low, p.z() - std::abs(zrow.z()) * s[1] - s[0]);
          break;
        case mjGEOM_CYLINDER:
          low = std::min(low, p.z() - std::abs(zrow.z()) * s[1] -
                                  s[0] * std::sqrt(std::max(0.0, 1 - zrow.z() * zrow.z())));
          break;
        case mjGEOM_ELLIPSOID:
          low =
              std::min(low, p.z() - (zrow.cwiseProduct(Eigen::Vector3d(s[0], s[1], s[2]))).norm());
          break;
        case mjGEOM_MESH: {
          const int mesh = m->geom_dataid[g];
          const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
          for (int k = 0; k < m->mesh_vertnum[mesh]; ++k) {
            low = std::min(low,
                           p.z() + zrow.dot(Eigen::Vector3d(v[3 * k], v[3 * k + 1], v[3 * k + 2])));
          }
          break;
        }
        default:
          break;
      }
    }
    return low;
  }

  // The target's extent along the closing axis between the open fingers at the grasp pose:
  // rays along -/+closing through the fingers' span (5 x 3 rays each way), the target's geoms
  // only. 0 when no ray meets it.
  double width_between_fingers(const Grasp& grasp, int target) {
    const Eigen::Matrix3d R = grasp.pose.topLeftCorner<3, 3>();
    const Eigen::Vector3d o = grasp.pose.topRightCorner<3, 1>();
    const Eigen::Vector3d c = R * hand.closing, a = R * hand.approach, w = c.cross(a);
    const HandBox& f = hand.fingers[1];
    const double fa = f.center.dot(hand.approach), ha = f.half_size.dot(hand.approach.cwiseAbs());
    const double hw = f.half_size.dot(hand.closing.cross(hand.approach).cwiseAbs());
    const double reach = 0.5 * (hand.fingers[1].center - hand.fingers[0].center).norm() + 0.3;
    std::vector<mjtByte> saved(m->geom_group, m->geom_group + m->ngeom);
    for (int g = 0; g < m->ngeom; ++g) {
      m->geom_group[g] = object_of[static_cast<std::size_t>(g)] == target ? 1 : 0;
    }
    const mjtByte groups[mjNGROUP] = {0, 1, 0, 0, 0, 0};
    double hi = -1e300, lo = 1e300;
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d base = o + (fa + ha * (i - 2) / 2.0) * a + hw * (j - 1) * w;
        for (double side : {1.0, -1.0}) {
          const Eigen::Vector3d start = base + side * reach * c, dir = -side * c;
          int geom = -1;
          const mjtNum t = mj_ray(m, d, start.data(), dir.data(), groups, 1, -1, &geom);
          if (t < 0) continue;
          const double at = (start + t * dir - o).dot(c);
          if (side > 0)
            hi = std::max(hi, at);
          else
            lo = std::min(lo, at);
        }
      }
    }
    std::copy(saved.begin(), saved.end(), m->geom_group);
    return hi > lo ? hi - lo : 0.0;
  }

  Eigen::Vector3d body_position(int target) const {
    return vec(d->xpos + 3 * body_of_object[static_cast<std::size_t>(target)]);
  }
  Eigen::Quaterniond body_orientation(int target) const {
    const mjtNum* q = d->xquat + 4 * body_of_object[static_cast<std::size_t>(target)];
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  }

  // MuJoCo reset the state after bad accelerations, positions or velocities, or dropped
  // contacts from a full buffer: the physics of this run cannot be trusted.
  bool unstable() const {
    for (int w :
         {mjWARN_BADQACC, mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_CONTACTFULL, mjWARN_CNSTRFULL}) {
      if (d->warning[w].number > 0) return true;
    }
    return false;
  }
  void clear_warnings() {
    for (mjWarningStat& w : d->warning) w = mjWarningStat{};
  }
  // The approach stopped at a contact of a state that stable physics reached (or the pre-grasp
  // itself): the collision holds even if the step that found it overflowed MuJoCo's buffers.
  bool hit_before_unstable = false;  // of the last run

  Snapshot snapshot() const;
  GraspResult run(const Grasp& grasp, int target, Snapshot* before, Snapshot* after);
  bool approach(const Grasp& grasp, int target, GraspResult& r);
  bool move_z(double dz, double duration);
  void hold();
  mjData* hold_start = nullptr;  // the state before the hold, for its second try

  // The fingers' servo goals run from the pre-shape to 5 cm past closed at the closing speed,
  // then stay: a finger stopped by the object pushes with the closing force (forcerange), one
  // that meets nothing closes to its joint limit.
  void close_fingers() {
    const double end = hand.finger_travel + kFingerGoalPast;
    const int ramp = std::max(
        1, static_cast<int>(std::ceil((end - preshape) / options.finger_speed / options.timestep)));
    const int settle = static_cast<int>(std::lround(options.settle_time / options.timestep));
    for (int k = 0; k < ramp + settle; ++k) {
      const double goal =
          preshape + (end - preshape) * std::min(1.0, static_cast<double>(k + 1) / ramp);
      d->ctrl[act_finger[0]] = d->ctrl[act_finger[1]] = goal;
      step();
    }
  }
};

// The approach from the pre-grasp to the grasp: false (with the cause) when the hand meets the
// table or another object, is blocked, or knocks the target away.
bool Simulator::Impl::approach(const Grasp& grasp, int target, GraspResult& r) {
  const Eigen::Vector3d from = grasp.pre_grasp.topRightCorner<3, 1>();
  const Eigen::Vector3d to = grasp.pose.topRightCorner<3, 1>();
  const Eigen::Vector3d p0 = body_position(target);
  const Eigen::Quaterniond q0 = body_orientation(target);
  const double travel = (to - from).norm() / options.approach_speed;
  const int settle = static_cast<int>(std::lround(options.settle_time / options.timestep));
  const int moving = static_cast<int>(std::ceil(travel / options.timestep));
  for (int k = 0; k < settle + moving + settle; ++k) {
    const double s =
        std::clamp(static_cast<double>(k - settle + 1) / std::max(1, moving), 0.0, 1.0);
    const Eigen::Vector3d goal = from + s * (to - from);
    for (int i = 0; i < 3; ++i) d->ctrl[act_slide[i]] = goal[i];
    const bool stable = !unstable();  // up to the state this step starts from
    step();
    const std::string hit = foreign_contact(target);  // the contacts of that state
    if (!hit.empty()) {
      r.cause = Cause::kApproachCollision;
      r.hit = hit;
      hit_before_unstable = stable;
      return false;
    }
  }
  const bool blocked = (hand_position() - to).norm() > options.blocked_distance;
  const bool knocked = (body_position(target) - p0).norm() > options.knocked_distance ||
                       body_orientation(target).angularDistance(q0) > 20.0 * M_PI / 180.0;
  if (!blocked && !knocked) return true;
  if (r.object_width > opening()) {
    r.cause = Cause::kWiderThanOmega;
  } else {
    r.cause = Cause::kApproachCollision;
    r.hit = "target";
  }
  return false;
}

// The hold at the hold's time step; if MuJoCo reports bad accelerations there (a stiff finger
// servo, a 235 N grip, can diverge at 10 ms), the hold again from its start at the motion's
// time step, which the servos are stable at by construction (mjcf.cpp).
void Simulator::Impl::hold() {
  if (hold_start == nullptr) hold_start = mj_makeData(m);
  mj_copyData(hold_start, m, d);
  const int saved_steps = steps;
  for (double dt : {options.hold_timestep, options.timestep}) {
    m->opt.timestep = dt;
    const int n = static_cast<int>(std::lround(options.hold_time / dt));
    for (int k = 0; k < n && !unstable(); ++k) step();
    m->opt.timestep = options.timestep;
    if (!unstable() || dt == options.timestep) return;
    mj_copyData(d, m, hold_start);
    steps = saved_steps;
  }
}

// The hand moved by dz along the world's +Z in `duration`, then the settle time.
bool Simulator::Impl::move_z(double dz, double duration) {
  const double z0 = d->ctrl[act_slide[2]];
  const int moving = static_cast<int>(std::ceil(duration / options.timestep));
  const int settle = static_cast<int>(std::lround(options.settle_time / options.timestep));
  for (int k = 0; k < moving + settle; ++k) {
    d->ctrl[act_slide[2]] = z0 + dz * std::min(1.0, static_cast<double>(k + 1) / moving);
    step();
  }
  return !unstable();
}

GraspResult Simulator::Impl::run(const Grasp& grasp, int target, Snapshot* before,
                                 Snapshot* after) {
  const double cpu0 = thread_cpu_s();
  GraspResult r;
  hit_before_unstable = false;
  reset(grasp, grasp.pose);
  r.object_width = width_between_fingers(grasp, target);
  const double omega = opening();
  reset(grasp, grasp.pre_grasp);
  auto fail_on_width = [&](Cause otherwise) {
    r.cause = r.object_width > omega ? Cause::kWiderThanOmega : otherwise;
  };
  auto held = [&] {
    return lowest_point(target) >= options.success_height && finger_touches(0, target) &&
           finger_touches(1, target);
  };
  if (approach(grasp, target, r)) {
    if (before) *before = snapshot();
    close_fingers();
    if (!finger_touches(0, target) || !finger_touches(1, target)) {
      fail_on_width(Cause::kEmptyAtClosing);
    } else if (!move_z(options.lift_height, options.lift_height / options.lift_speed) || !held()) {
      fail_on_width(Cause::kSlippedDuringLift);
    } else {
      freeze_others(target);
      hold();
      thaw();
      if (!held()) fail_on_width(Cause::kDroppedDuringHold);
    }
  } else if (before) {
    *before = snapshot();
  }
  if (unstable() && !hit_before_unstable) r.cause = Cause::kSimulationError;
  r.success = r.cause == Cause::kNone;
  r.lift_height = lowest_point(target);
  r.end_time = d->time;
  r.steps = steps;
  if (after) *after = snapshot();
  r.cpu_s = thread_cpu_s() - cpu0;
  return r;
}

Snapshot Simulator::Impl::snapshot() const {
  Snapshot s;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_type[g] == mjGEOM_PLANE) continue;  // the table's second geom, for boxes
    GeomState gs;
    gs.object = object_of[static_cast<std::size_t>(g)];
    gs.position = vec(d->geom_xpos + 3 * g);
    gs.rotation = mat(d->geom_xmat + 9 * g);
    gs.size = vec(m->geom_size + 3 * g);
    switch (m->geom_type[g]) {
      case mjGEOM_SPHERE:
        gs.type = Part::Type::kSphere;
        break;
      case mjGEOM_CAPSULE:
        gs.type = Part::Type::kCapsule;
        break;
      case mjGEOM_CYLINDER:
        gs.type = Part::Type::kCylinder;
        break;
      case mjGEOM_ELLIPSOID:
        gs.type = Part::Type::kEllipsoid;
        break;
      case mjGEOM_MESH: {
        gs.type = Part::Type::kMesh;
        const int mesh = m->geom_dataid[g];
        const int n = m->mesh_vertnum[mesh];
        const float* v = m->mesh_vert + 3 * m->mesh_vertadr[mesh];
        const int stride = std::max(1, n / 150);
        for (int k = 0; k < n; k += stride) {
          gs.vertices.push_back(
              gs.position + gs.rotation * Eigen::Vector3d(v[3 * k], v[3 * k + 1], v[3 * k + 2]));
        }
        break;
      }
      default:
        gs.type = Part::Type::kBox;
    }
    s.geoms.push_back(std::move(gs));
  }
  return s;
}

Simulator::Simulator(const SimScene& scene, const HandVolume& hand, const ExecuteOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->options = options;
  impl_->hand = hand;
  impl_->build(scene);
}

Simulator::~Simulator() = default;

GraspResult Simulator::execute(const Grasp& grasp, int target, Snapshot* before, Snapshot* after) {
  if (!grasp.pose.allFinite() || !grasp.pre_grasp.allFinite()) {
    GraspResult r;
    r.cause = Cause::kEmptyAtClosing;
    return r;
  }
  return impl_->run(grasp, target, before, after);
}

bool Simulator::sweep_free(const Grasp& grasp) {
  Impl& im = *impl_;
  const Eigen::Vector3d from = grasp.pre_grasp.topRightCorner<3, 1>();
  const Eigen::Vector3d to = grasp.pose.topRightCorner<3, 1>();
  const int n = std::max(1, static_cast<int>(std::ceil((to - from).norm() / 0.0025)));
  im.reset(grasp, grasp.pre_grasp);
  for (int k = 0; k <= n; ++k) {
    const Eigen::Vector3d p = from + (to - from) * (static_cast<double>(k) / n);
    for (int i = 0; i < 3; ++i) im.d->qpos[im.slide_qpos[i]] = p[i];
    mj_fwdPosition(im.m, im.d);
    for (int i = 0; i < im.d->ncon; ++i) {
      const mjContact& c = im.d->contact[i];
      if (c.dist > 0) continue;
      if (im.is_hand(c.geom1) != im.is_hand(c.geom2)) return false;  // anything, target too
    }
  }
  return true;
}

Snapshot Simulator::snapshot_at(const Grasp& grasp) {
  impl_->reset(grasp, grasp.pose);
  return impl_->snapshot();
}

}  // namespace primgrasp::sim
