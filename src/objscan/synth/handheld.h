// Synthetic handheld scans (issue 21): a still camera watches an object
// turned in one or two hands in front of a static background, the scans the
// paper could not reconstruct ("we also did not reconstruct handheld
// scans", Choi et al. 2016, sec. 3).
//
// World axes as every synth scene (z up, metres): a textured table top (the
// plane z = 0) and a wall (the plane y = 1.6) behind; the camera at
// (0, -0.52, 0.42) looks at the object's mean position (0, 0, 0.36), so the
// background lies at 0.8-2 m and the object at 0.45-0.6 m. The object
// (handheld_object_names()) turns through 360 degrees in all at a constant
// speed: first about a near-vertical axis (its sides pass the camera), the
// axis tipping over to the horizontal camera x axis between 10% and 50% of
// the scan (top and bottom come into view), with a slow wobble; its centre
// drifts by shift_m. It is held by a
// hand at a time, left and right in turn: each grip lasts grip_s seconds,
// the next hand approaches before the last lets go (handover), and a hand
// that lets go retreats to its shoulder outside the view. A hand is a palm,
// fingers and a thumb on the object's surface at the contact point of its
// grip (fixed in the object's frame while it holds) and a forearm to the
// shoulder, all skin-coloured (Texture noise about hand_albedo). Lighting is
// mostly ambient, as indoors.
//
// Ground truth per frame: object_from_camera (the camera in the object's
// frame, what handheld reconstruction estimates) and labels (which of
// background, object, hand each pixel sees). The object's surface is
// make_scene(object) (the object alone in its frame), so eval's
// "synth:<object>" reference is its analytic surface.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "objscan/core/camera.h"
#include "objscan/core/frame.h"
#include "objscan/core/image.h"
#include "objscan/core/trajectory.h"
#include "objscan/synth/noise.h"
#include "objscan/synth/render.h"
#include "objscan/synth/scene.h"

namespace objscan::synth {

// What a pixel of a handheld frame sees (the exact view, before noise).
enum class PixelLabel : std::uint8_t { kNone = 0, kBackground = 1, kObject = 2, kHand = 3 };

struct HandheldOptions {
  std::size_t frames = 600;  // 20 s at 30 Hz
  double fps = 30.0;         // frame rate: timestamp_s = index / fps
  double turns = 1.0;        // total rotation of the object over the scan, turns (1 = 360 degrees)
  double shift_m = 0.04;     // amplitude of the drift of the object's centre
  double grip_s = 3.0;       // seconds one hand holds before the other takes over
  int hands = 2;             // 1: the same (right) hand regrips; 2: left and right in turn
  Eigen::Vector3f hand_albedo{0.80f, 0.58f, 0.47f};  // skin (or a glove's colour)
  std::uint64_t seed = 1;                            // contact points, wobble phases, sensor noise

  void check() const;
};

// The objects a handheld scan can turn, each also a make_scene() name.
std::vector<std::string> handheld_object_names();
// The object's solids in its own frame (origin near its centre).
std::vector<Primitive> handheld_object(const std::string& name);

// Per frame: the world (still camera) and the object's pose.
class HandheldSequence {
 public:
  // Throws InvalidArgument for bad options, an unknown object or a camera
  // inside a solid.
  HandheldSequence(const std::string& object, const PinholeCamera& camera, const HandheldOptions& options = {},
                   const NoiseOptions& noise = NoiseOptions::carmine());

  std::size_t size() const { return options_.frames; }
  const PinholeCamera& camera() const { return camera_; }
  const Pose& world_from_camera() const { return world_from_camera_; }
  const HandheldOptions& options() const { return options_; }
  const std::string& object() const { return object_; }
  Pose world_from_object(std::size_t i) const { return world_from_object_.at(i); }
  // The ground truth: the camera in the object's frame per frame (index = i).
  Trajectory object_from_camera() const;

  // The whole scene at frame i (background, the object, the hands present)
  // and the primitive index ranges of each part.
  struct FrameScene {
    Scene scene;
    int object_first = 0, object_last = 0;  // [first, last) of scene.primitives()
    int hands_first = 0, hands_last = 0;
  };
  FrameScene scene_at(std::size_t i) const;
  // The hands' solids at frame i in the object's frame (for "how much of the
  // mesh is hand" measures), empty where no hand is present.
  std::vector<Primitive> hands_in_object(std::size_t i) const;

  // Frame i: depth and colour through the sensor model, timestamp, index
  // and world_from_camera_gt = object_from_camera; labels (optional) the
  // exact view's PixelLabel per pixel.
  void render(std::size_t i, RgbdFrame& out, RenderBuffers& scratch, ImageU8* labels = nullptr) const;

 private:
  struct Grip {
    double start_s = 0.0, end_s = 0.0;  // holding between these (approach before, retreat after)
    int hand = 0;                       // 0 left, 1 right
    Pose object_from_hand;              // the hand's frame (z into the object) while it holds
  };
  std::vector<Primitive> hand_parts(const Pose& world_from_hand, const Eigen::Vector3d& shoulder) const;
  std::vector<Primitive> hands_at(std::size_t i) const;  // in the world
  void plan_grips();

  std::string object_;
  std::vector<Primitive> object_parts_;  // in the object's frame
  PinholeCamera camera_;
  HandheldOptions options_;
  NoiseOptions noise_;
  Pose world_from_camera_;
  std::vector<Pose> world_from_object_;
  std::vector<Grip> grips_;
};

}  // namespace objscan::synth
