#include "objscan/synth/scenes.h"

#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "objscan/core/error.h"
#include "objscan/synth/handheld.h"

namespace objscan::synth {

namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;

constexpr double kPi = std::numbers::pi;

// A placement: rotation by yaw about world z, then translation.
Pose placed(const Vector3d& t, double yaw_rad) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = t;
  return T;
}

// The textures of one tabletop, textured or flat.
struct TabletopLook {
  Texture floor, box, cylinder, sphere, book, chair, chair_back;
};

TabletopLook textured_look() {
  TabletopLook l;
  l.floor = Texture::make(Pattern::kChecker, {0.58f, 0.47f, 0.36f}, {0.28f, 0.21f, 0.15f}, 0.12, 21);
  l.box = Texture::make(Pattern::kNoise, {0.12f, 0.25f, 0.65f}, {0.85f, 0.9f, 0.95f}, 0.05, 11);
  l.cylinder = Texture::make(Pattern::kStripes, {0.75f, 0.15f, 0.1f}, {0.95f, 0.82f, 0.3f}, 0.04, 12);
  l.sphere = Texture::make(Pattern::kChecker, {0.1f, 0.45f, 0.2f}, {0.9f, 0.9f, 0.85f}, 0.035, 13);
  l.book = Texture::make(Pattern::kStripes, {0.2f, 0.2f, 0.25f}, {0.9f, 0.4f, 0.5f}, 0.025, 15);
  l.chair = Texture::make(Pattern::kNoise, {0.4f, 0.22f, 0.08f}, {0.85f, 0.6f, 0.35f}, 0.06, 14);
  l.chair_back = Texture::make(Pattern::kStripes, {0.45f, 0.25f, 0.1f}, {0.8f, 0.58f, 0.32f}, 0.05, 16);
  return l;
}

TabletopLook flat_look() {
  TabletopLook l;
  l.floor = Texture::flat({0.6f, 0.6f, 0.6f});
  l.box = Texture::flat({0.2f, 0.35f, 0.7f});
  l.cylinder = Texture::flat({0.75f, 0.2f, 0.15f});
  l.sphere = Texture::flat({0.2f, 0.6f, 0.3f});
  l.book = Texture::flat({0.8f, 0.8f, 0.3f});
  l.chair = l.chair_back = Texture::flat({0.6f, 0.4f, 0.2f});
  return l;
}

// A chair at `at` (floor level), rotated by yaw: seat, back, four legs.
void add_chair(Scene& s, const Vector3d& at, double yaw_rad, const TabletopLook& look) {
  const Pose world_from_chair = placed(at, yaw_rad);
  const auto part = [&](const Vector3d& t) { return world_from_chair * placed(t, 0.0); };
  std::vector<Primitive> parts;
  parts.push_back(Primitive::box(part({0.0, 0.0, 0.32}), {0.16, 0.15, 0.02}, look.chair));  // seat 0.30..0.34
  // Back: x within the seat's, 5 mm behind its back edge, 1 cm into the seat.
  parts.push_back(Primitive::box(part({0.0, 0.14, 0.50}), {0.15, 0.015, 0.17}, look.chair_back));
  const double leg_top = 0.31, leg_half = (leg_top + kSinkM) / 2.0;  // 1 cm into the seat
  for (const double x : {-0.13, 0.13})
    for (const double y : {-0.12, 0.12})
      parts.push_back(Primitive::cylinder(part({x, y, leg_top - leg_half}), 0.016, leg_half, look.chair));
  s.add_composite(parts);
}

void add_tabletop(Scene& s, const TabletopLook& look) {
  s.add(Primitive::plane(Pose::Identity(), look.floor));
  s.add(Primitive::box(placed({0.28, -0.18, 0.10 - kSinkM}, 0.45), {0.12, 0.08, 0.10}, look.box));
  s.add(Primitive::cylinder(placed({-0.25, -0.18, 0.13 - kSinkM}, 0.3), 0.07, 0.13, look.cylinder));
  s.add(Primitive::sphere({-0.12, 0.28, 0.11 - kSinkM}, 0.11, look.sphere));
  s.add(Primitive::box(placed({0.0, -0.36, 0.02 - kSinkM}, -0.2), {0.10, 0.07, 0.02}, look.book));
  add_chair(s, {0.32, 0.30, 0.0}, -0.5, look);
}

Scene tabletop(const std::string& name, const TabletopLook& look) {
  Scene s(name, {0.03, 0.05, 0.2});
  add_tabletop(s, look);
  return s;
}

Scene floor_only() {
  Scene s("floor", Vector3d::Zero());
  s.add(Primitive::plane(Pose::Identity(), textured_look().floor));
  return s;
}

// One relief element on the wall (plane y = wall_y) at grid cell n.
void add_relief(Scene& s, int n, const Vector3d& at, const Texture& look) {
  const double tilt = 0.3 * (n % 4);  // rotation about the wall normal
  Pose T = Pose::Identity();
  T.translation() = at;
  T.linear() = Eigen::AngleAxisd(tilt, Vector3d::UnitY()).toRotationMatrix();
  switch (n % 3) {
    case 0: s.add(Primitive::sphere(at, 0.08 + 0.02 * (n % 2), look)); break;
    case 1: s.add(Primitive::box(T, {0.07 + 0.02 * (n % 2), 0.06, 0.09}, look)); break;
    default:  // a pipe: cylinder with its axis in the wall plane
      T.linear() = T.linear() * Eigen::AngleAxisd(kPi / 2, Vector3d::UnitY()).toRotationMatrix();
      s.add(Primitive::cylinder(T, 0.05, 0.12, look));
  }
}

Scene wall() {
  constexpr double kWallY = 1.0;
  Lighting unlit;
  unlit.ambient = 1.0f;
  unlit.diffuse = 0.0f;
  Scene s("wall", {0.0, kWallY, 1.0}, unlit);
  const Texture grey = Texture::flat({0.7f, 0.7f, 0.7f});
  s.add(Primitive::plane(Pose::Identity(), grey));
  Pose world_from_wall = Pose::Identity();  // local +z (outward) = world -y
  world_from_wall.linear() = Eigen::AngleAxisd(kPi / 2, Vector3d::UnitX()).toRotationMatrix();
  world_from_wall.translation() = Vector3d(0.0, kWallY, 0.0);
  s.add(Primitive::plane(world_from_wall, grey));
  for (int col = 0; col < 7; ++col)
    for (int row = 0; row < 3; ++row) {
      const int n = 3 * col + row;
      const Vector3d at(-1.5 + 0.5 * col + 0.06 * std::cos(2.3 * n), kWallY,
                        0.6 + 0.4 * row + 0.08 * std::sin(1.7 * n));
      add_relief(s, n, at, grey);
    }
  return s;
}

// The looks of the hanging object: a model aeroplane, textured or flat.
struct AeroplaneLook {
  Texture fuselage, wing, tail, engine, ceiling;
};

AeroplaneLook aeroplane_look(bool textured) {
  AeroplaneLook l;
  if (textured) {
    l.fuselage = Texture::make(Pattern::kStripes, {0.85f, 0.85f, 0.9f}, {0.15f, 0.2f, 0.55f}, 0.06, 31);
    l.wing = Texture::make(Pattern::kChecker, {0.8f, 0.78f, 0.7f}, {0.55f, 0.1f, 0.1f}, 0.05, 32);
    l.tail = Texture::make(Pattern::kNoise, {0.9f, 0.6f, 0.1f}, {0.3f, 0.15f, 0.05f}, 0.03, 33);
    l.engine = Texture::make(Pattern::kNoise, {0.2f, 0.2f, 0.22f}, {0.7f, 0.7f, 0.75f}, 0.02, 34);
    l.ceiling = Texture::make(Pattern::kChecker, {0.9f, 0.9f, 0.88f}, {0.6f, 0.6f, 0.58f}, 0.6, 35);
  } else {
    l.fuselage = Texture::flat({0.8f, 0.8f, 0.82f});
    l.wing = Texture::flat({0.75f, 0.74f, 0.7f});
    l.tail = Texture::flat({0.8f, 0.55f, 0.15f});
    l.engine = Texture::flat({0.35f, 0.35f, 0.38f});
    l.ceiling = Texture::flat({0.85f, 0.85f, 0.83f});
  }
  return l;
}

// A model aeroplane (1 m span, 0.8 m long) hanging at `at`, nose along
// world +x rotated by yaw: fuselage, nose, wings with two engines, tail
// plane and fin. Parts overlap by a few millimetres (no coplanar faces).
void add_aeroplane(Scene& s, const Vector3d& at, double yaw_rad, const AeroplaneLook& look) {
  const Pose world_from_plane = placed(at, yaw_rad);
  const auto part = [&](const Vector3d& t) { return world_from_plane * placed(t, 0.0); };
  // A cylinder's axis is its local z: turned onto the plane's x.
  const auto along_x = [&](const Vector3d& t) {
    Pose T = part(t);
    T.linear() = T.linear() * Eigen::AngleAxisd(kPi / 2, Vector3d::UnitY()).toRotationMatrix();
    return T;
  };
  std::vector<Primitive> parts;
  parts.push_back(Primitive::cylinder(along_x({0.0, 0.0, 0.0}), 0.06, 0.36, look.fuselage));
  parts.push_back(Primitive::sphere(world_from_plane * Vector3d(0.355, 0.0, 0.0), 0.059, look.fuselage));
  parts.push_back(Primitive::box(part({0.04, 0.0, -0.02}), {0.11, 0.5, 0.014}, look.wing));
  for (const double y : {-0.24, 0.24})
    parts.push_back(Primitive::cylinder(along_x({0.07, y, -0.055}), 0.04, 0.1, look.engine));
  parts.push_back(Primitive::box(part({-0.31, 0.0, 0.01}), {0.06, 0.18, 0.01}, look.tail));
  parts.push_back(Primitive::box(part({-0.31, 0.0, 0.1}), {0.07, 0.008, 0.09}, look.tail));
  s.add_composite(parts);
}

// The hanging object: the aeroplane at 1.5 m under a ceiling at 4.5 m (3 m
// above it, beyond the tracker's 3 m depth range from wherever the "object"
// path's camera is), and nothing else: the object is all there is to track.
Scene hanging_object(const std::string& name, bool textured) {
  const Vector3d at(0.0, 0.0, 1.5);
  Scene s(name, at);
  const AeroplaneLook look = aeroplane_look(textured);
  Pose ceiling = Pose::Identity();  // local +z (outward) = world -z
  ceiling.linear() = Eigen::AngleAxisd(kPi, Vector3d::UnitX()).toRotationMatrix();
  ceiling.translation() = Vector3d(0.0, 0.0, 4.5);
  s.add(Primitive::plane(ceiling, look.ceiling));
  add_aeroplane(s, at, 0.4, look);
  return s;
}

}  // namespace

std::vector<std::string> scene_names() {
  std::vector<std::string> names = {"tabletop", "textureless", "floor", "wall", "object", "object-textureless"};
  for (const std::string& n : handheld_object_names()) names.push_back(n);
  return names;
}

Scene make_scene(const std::string& name) {
  if (name == "tabletop") return tabletop(name, textured_look());
  if (name == "textureless") return tabletop(name, flat_look());
  if (name == "floor") return floor_only();
  if (name == "wall") return wall();
  if (name == "object") return hanging_object(name, true);
  if (name == "object-textureless") return hanging_object(name, false);
  for (const std::string& n : handheld_object_names())
    if (name == n) {  // a handheld scan's object alone, in its own frame
      Scene s(name, Vector3d::Zero());
      s.add_composite(handheld_object(name));
      return s;
    }
  throw InvalidArgument(
      fmt::format("unknown synth scene '{}' (known: {})", name, fmt::join(scene_names(), ", ")));
}

}  // namespace objscan::synth
