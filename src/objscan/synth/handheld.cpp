#include "objscan/synth/handheld.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <span>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "objscan/core/error.h"
#include "objscan/synth/path.h"
#include "objscan/synth/random.h"

namespace objscan::synth {

namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;
constexpr double kPi = std::numbers::pi;

// The still camera and the object's mean position (see the header).
const Vector3d kEye(0.0, -0.52, 0.42);
const Vector3d kObjectCenter(0.0, 0.0, 0.36);
// The shoulders, outside the view, left and right.
const Vector3d kShoulder[2] = {Vector3d(-0.55, -0.15, 0.12), Vector3d(0.55, -0.15, 0.12)};
constexpr double kWallY = 1.6;   // the wall plane y
constexpr double kReachS = 0.6;  // approach and retreat, seconds
constexpr double kPalmHalfThick = 0.01;

Pose at(const Vector3d& t) {
  Pose T = Pose::Identity();
  T.translation() = t;
  return T;
}

Pose rotated(const Vector3d& t, const Vector3d& axis, double angle) {
  Pose T = at(t);
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  return T;
}

// A cylinder whose axis runs from a to b.
Primitive segment(const Vector3d& a, const Vector3d& b, double radius, const Texture& look) {
  const Vector3d z = (b - a).normalized();
  const Vector3d helper = std::abs(z.z()) < 0.9 ? Vector3d::UnitZ() : Vector3d::UnitX();
  const Vector3d x = helper.cross(z).normalized();
  Pose T = at(0.5 * (a + b));
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  return Primitive::cylinder(T, radius, 0.5 * (b - a).norm(), look);
}

std::vector<Primitive> mug() {
  const Texture body = Texture::make(Pattern::kNoise, {0.12f, 0.25f, 0.62f}, {0.85f, 0.88f, 0.95f}, 0.025, 41);
  const Texture handle = Texture::make(Pattern::kNoise, {0.12f, 0.25f, 0.62f}, {0.3f, 0.45f, 0.8f}, 0.02, 42);
  return {Primitive::cylinder(Pose::Identity(), 0.045, 0.05, body),  // 9 cm across, 10 cm tall
          Primitive::box(at({0.057, 0.0, 0.03}), {0.016, 0.007, 0.006}, handle),
          Primitive::box(at({0.057, 0.0, -0.03}), {0.016, 0.007, 0.006}, handle),
          Primitive::box(at({0.070, 0.0, 0.0}), {0.006, 0.0075, 0.036}, handle)};
}

std::vector<Primitive> bottle() {
  const Texture glass = Texture::make(Pattern::kStripes, {0.1f, 0.5f, 0.25f}, {0.8f, 0.9f, 0.8f}, 0.03, 43);
  const Texture cap = Texture::make(Pattern::kNoise, {0.9f, 0.9f, 0.2f}, {0.2f, 0.2f, 0.7f}, 0.01, 44);
  return {Primitive::cylinder(at({0.0, 0.0, -0.02}), 0.034, 0.07, glass),
          Primitive::sphere({0.0, 0.0, 0.05}, 0.034, glass),
          Primitive::cylinder(at({0.0, 0.0, 0.095}), 0.013, 0.025, glass),
          Primitive::cylinder(at({0.0, 0.0, 0.125}), 0.0155, 0.008, cap)};
}

std::vector<Primitive> toy() {
  const Texture torso = Texture::make(Pattern::kChecker, {0.9f, 0.8f, 0.1f}, {0.15f, 0.25f, 0.7f}, 0.025, 45);
  const Texture head = Texture::make(Pattern::kNoise, {0.2f, 0.7f, 0.3f}, {0.95f, 0.95f, 0.9f}, 0.02, 46);
  const Texture limb = Texture::make(Pattern::kStripes, {0.2f, 0.3f, 0.8f}, {0.9f, 0.9f, 0.3f}, 0.02, 47);
  return {Primitive::box(rotated({0.0, 0.0, 0.0}, Vector3d::UnitZ(), 0.0), {0.04, 0.03, 0.045}, torso),
          Primitive::sphere({0.0, 0.0, 0.068}, 0.03, head),
          Primitive::box(rotated({0.052, 0.0, 0.01}, Vector3d::UnitY(), 0.35), {0.012, 0.013, 0.035}, limb),
          Primitive::box(rotated({-0.052, 0.0, 0.01}, Vector3d::UnitY(), -0.35), {0.012, 0.013, 0.035}, limb),
          Primitive::cylinder(at({0.02, 0.0, -0.06}), 0.014, 0.025, limb),
          Primitive::cylinder(at({-0.02, 0.0, -0.06}), 0.014, 0.025, limb)};
}

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

// The union's signed distance of a set of solids.
double sdf_of(const std::vector<Primitive>& parts, const Vector3d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const Primitive& q : parts) d = std::min(d, q.sdf(p));
  return d;
}

// Where the ray from the origin along dir leaves the solids (bisection).
Vector3d surface_along(const std::vector<Primitive>& parts, const Vector3d& dir) {
  double inside = 0.0, outside = 0.3;
  for (int k = 0; k < 50; ++k) {
    const double mid = 0.5 * (inside + outside);
    (sdf_of(parts, mid * dir) < 0.0 ? inside : outside) = mid;
  }
  return outside * dir;
}

}  // namespace

void HandheldOptions::check() const {
  require(frames >= 2, "handheld scan: frames must be >= 2 (got {})", frames);
  require(std::isfinite(fps) && fps > 0.0, "handheld scan: fps must be > 0 (got {})", fps);
  require(std::isfinite(turns) && turns >= 0.0 && turns <= 4.0, "handheld scan: turns must be in [0, 4] (got {})",
          turns);
  require(std::isfinite(shift_m) && shift_m >= 0.0 && shift_m <= 0.15,
          "handheld scan: shift_m must be in [0, 0.15] (got {})", shift_m);
  require(std::isfinite(grip_s) && grip_s >= 2.0 * kReachS, "handheld scan: grip_s must be >= {} s (got {})",
          2.0 * kReachS, grip_s);
  require(hands == 1 || hands == 2, "handheld scan: hands must be 1 or 2 (got {})", hands);
  require((hand_albedo.array() >= 0.0f).all() && (hand_albedo.array() <= 1.0f).all(),
          "handheld scan: hand_albedo must be in [0, 1]");
}

std::vector<std::string> handheld_object_names() { return {"mug", "bottle", "toy"}; }

std::vector<Primitive> handheld_object(const std::string& name) {
  if (name == "mug") return mug();
  if (name == "bottle") return bottle();
  if (name == "toy") return toy();
  throw InvalidArgument(
      fmt::format("unknown handheld object '{}' (known: {})", name, fmt::join(handheld_object_names(), ", ")));
}

HandheldSequence::HandheldSequence(const std::string& object, const PinholeCamera& camera,
                                   const HandheldOptions& options, const NoiseOptions& noise)
    : object_(object), object_parts_(handheld_object(object)), camera_(camera), options_(options), noise_(noise) {
  camera_.check();
  options_.check();
  noise_.check();
  world_from_camera_ = look_at(kEye, kObjectCenter);
  // The object's motion: constant angular speed about an axis tipping from
  // vertical to the camera's x axis, wobbling; a slow drift of its centre.
  std::mt19937_64 rng(hash_combine(options_.seed, 0x68616e64ULL));
  double phase[6];
  for (double& p : phase) p = uniform(rng, 0.0, 2.0 * kPi);
  const double duration_s = static_cast<double>(options_.frames) / options_.fps;
  const double omega = 2.0 * kPi * options_.turns / duration_s;
  const double dt = 1.0 / options_.fps;
  Eigen::Matrix3d R = Eigen::AngleAxisd(phase[0], Vector3d::UnitZ()).toRotationMatrix();
  world_from_object_.resize(options_.frames);
  for (std::size_t i = 0; i < options_.frames; ++i) {
    const double u = static_cast<double>(i) / static_cast<double>(options_.frames);
    Pose T = Pose::Identity();
    T.linear() = R;
    T.translation() = kObjectCenter + options_.shift_m * Vector3d(std::sin(2.0 * kPi * 0.7 * u + phase[1]),
                                                                  0.5 * std::sin(2.0 * kPi * 1.1 * u + phase[2]),
                                                                  0.6 * std::sin(2.0 * kPi * 0.9 * u + phase[3]));
    world_from_object_[i] = T;
    const double tip = 0.5 * kPi * smoothstep((u + 0.5 / static_cast<double>(options_.frames)) * 2.5 - 0.25);
    const Vector3d axis = (std::cos(tip) * Vector3d::UnitZ() + std::sin(tip) * Vector3d::UnitX() +
                           0.25 * std::sin(2.0 * kPi * 1.7 * u + phase[4]) * Vector3d::UnitY())
                              .normalized();
    R = so3_exp(omega * dt * axis) * R;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
    R = svd.matrixU() * svd.matrixV().transpose();  // keep it a rotation
  }
  plan_grips();
  for (std::size_t i = 0; i < options_.frames; ++i) {
    const double d = scene_at(i).scene.sdf(kEye);
    require(d > 0.0, "handheld scan: at frame {} the camera is inside a solid (sdf {:.4f} m)", i, d);
  }
}

void HandheldSequence::plan_grips() {
  const double duration_s = static_cast<double>(options_.frames) / options_.fps;
  std::mt19937_64 rng(hash_combine(options_.seed, 0x67726970ULL));
  for (int k = 0; k * options_.grip_s < duration_s; ++k) {
    Grip g;
    g.start_s = k == 0 ? -kReachS : k * options_.grip_s;
    g.end_s = (k + 1) * options_.grip_s + 0.5 * kReachS;  // overlaps the next grip's approach: a handover
    g.hand = options_.hands == 2 ? k % 2 : 1;
    // The contact is chosen at the middle of the grip: the object turns the
    // hand with it by less than half a grip's rotation either way.
    const std::size_t frame = std::min(
        options_.frames - 1, static_cast<std::size_t>(std::max(0.0, 0.5 * (g.start_s + g.end_s)) * options_.fps));
    const Eigen::Matrix3d object_from_world = world_from_object_[frame].linear().transpose();
    const double side = g.hand == 0 ? -1.0 : 1.0;
    // The contact: on the hand's side, towards the back, up or down.
    const Vector3d d_world = Vector3d(side, uniform(rng, 0.0, 0.6), uniform(rng, -0.4, 0.4)).normalized();
    const Vector3d d = object_from_world * d_world;
    const Vector3d z = -d;  // into the object
    Vector3d up = object_from_world * Vector3d::UnitZ();
    up -= up.dot(z) * z;
    if (up.norm() < 1e-3) up = (object_from_world * Vector3d::UnitY()).cross(z);
    const Vector3d y = up.normalized();  // the fingers point up
    g.object_from_hand = Pose::Identity();
    g.object_from_hand.linear().col(0) = y.cross(z);
    g.object_from_hand.linear().col(1) = y;
    g.object_from_hand.linear().col(2) = z;
    g.object_from_hand.translation() = surface_along(object_parts_, d) + (kPalmHalfThick + 0.001) * d;
    grips_.push_back(g);
  }
}

std::vector<Primitive> HandheldSequence::hand_parts(const Pose& world_from_hand, const Vector3d& shoulder) const {
  const Texture skin = Texture::make(Pattern::kNoise, options_.hand_albedo, 0.88f * options_.hand_albedo, 0.02, 48);
  const auto part = [&](const Pose& hand_from_part) { return world_from_hand * hand_from_part; };
  std::vector<Primitive> parts;
  parts.push_back(Primitive::box(part(Pose::Identity()), {0.032, 0.04, kPalmHalfThick}, skin));  // palm
  // Fingers past the palm's top edge, bent towards the object.
  parts.push_back(
      Primitive::box(part(rotated({0.0, 0.066, 0.01}, Vector3d::UnitX(), -0.45)), {0.03, 0.03, 0.008}, skin));
  // The thumb along the palm's side.
  parts.push_back(Primitive::cylinder(part(rotated({0.041, 0.01, 0.007}, Vector3d::UnitX(), -1.3)), 0.01, 0.026, skin));
  const Vector3d wrist = world_from_hand * Vector3d(0.0, -0.035, -0.003);
  parts.push_back(segment(wrist, shoulder, 0.027, skin));  // the forearm
  return parts;
}

std::vector<Primitive> HandheldSequence::hands_at(std::size_t i) const {
  const double t = static_cast<double>(i) / options_.fps;
  std::vector<Primitive> out;
  for (const Grip& g : grips_) {
    if (t < g.start_s - kReachS || t > g.end_s + kReachS) continue;
    // 1 far (near the shoulder), 0 holding.
    const double away =
        t < g.start_s ? 1.0 - smoothstep((t - (g.start_s - kReachS)) / kReachS) : smoothstep((t - g.end_s) / kReachS);
    const Vector3d& shoulder = kShoulder[g.hand];
    Pose world_from_hand = world_from_object_[i] * g.object_from_hand;
    const Vector3d hold = world_from_hand.translation();
    world_from_hand.translation() = hold + 0.7 * away * (shoulder - hold);
    if (away > 0.0) world_from_hand.translation().y() -= 0.06 * std::sin(kPi * away);  // off the object's surface
    const std::vector<Primitive> parts = hand_parts(world_from_hand, shoulder);
    out.insert(out.end(), parts.begin(), parts.end());
  }
  return out;
}

Trajectory HandheldSequence::object_from_camera() const {
  Trajectory gt;
  for (std::size_t i = 0; i < options_.frames; ++i)
    gt.push_back({static_cast<double>(i) / options_.fps, static_cast<std::int64_t>(i),
                  world_from_object_[i].inverse() * world_from_camera_});
  return gt;
}

HandheldSequence::FrameScene HandheldSequence::scene_at(std::size_t i) const {
  Lighting indoor;
  indoor.ambient = 0.7f;
  indoor.diffuse = 0.3f;
  FrameScene f{Scene("handheld:" + object_, kObjectCenter, indoor)};
  const Texture table = Texture::make(Pattern::kChecker, {0.52f, 0.54f, 0.58f}, {0.3f, 0.32f, 0.36f}, 0.1, 49);
  const Texture wall = Texture::make(Pattern::kNoise, {0.85f, 0.86f, 0.84f}, {0.6f, 0.62f, 0.66f}, 0.3, 50);
  f.scene.add(Primitive::plane(Pose::Identity(), table));
  f.scene.add(Primitive::plane(rotated({0.0, kWallY, 0.0}, Vector3d::UnitX(), kPi / 2), wall));  // faces -y
  std::vector<Primitive> object;
  for (const Primitive& p : object_parts_) object.push_back(p.moved(world_from_object_.at(i)));
  f.object_first = static_cast<int>(f.scene.primitives().size());
  f.scene.add_composite(object);
  f.object_last = f.hands_first = static_cast<int>(f.scene.primitives().size());
  const std::vector<Primitive> hands = hands_at(i);
  for (std::size_t h = 0; h < hands.size(); h += 4) f.scene.add_composite(std::span(hands).subspan(h, 4));
  f.hands_last = static_cast<int>(f.scene.primitives().size());
  return f;
}

std::vector<Primitive> HandheldSequence::hands_in_object(std::size_t i) const {
  const Pose object_from_world = world_from_object_.at(i).inverse();
  std::vector<Primitive> out;
  for (const Primitive& p : hands_at(i)) out.push_back(p.moved(object_from_world));
  return out;
}

void HandheldSequence::render(std::size_t i, RgbdFrame& out, RenderBuffers& scratch, ImageU8* labels) const {
  require(i < size(), "handheld scan: frame {} is out of range (size {})", i, size());
  const FrameScene f = scene_at(i);
  render_exact(f.scene, camera_, world_from_camera_, {}, scratch, noise_.projector_in_camera());
  apply_sensor_noise(scratch, noise_, options_.seed, static_cast<std::int64_t>(i), out.depth_m, out.color);
  to_intensity(out.color, out.intensity);
  out.index = static_cast<std::int64_t>(i);
  out.timestamp_s = static_cast<double>(i) / options_.fps;
  out.world_from_camera_gt = world_from_object_[i].inverse() * world_from_camera_;
  if (!labels) return;
  labels->resize(camera_.width, camera_.height);
  for (int y = 0; y < camera_.height; ++y)
    for (int x = 0; x < camera_.width; ++x) {
      const int p = scratch.primitive(x, y);
      PixelLabel l = PixelLabel::kNone;
      if (p >= f.hands_first && p < f.hands_last)
        l = PixelLabel::kHand;
      else if (p >= f.object_first && p < f.object_last)
        l = PixelLabel::kObject;
      else if (p >= 0)
        l = PixelLabel::kBackground;
      (*labels)(x, y) = static_cast<std::uint8_t>(l);
    }
}

}  // namespace objscan::synth
