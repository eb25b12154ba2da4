// The named scenes. World axes: z up, floor z = 0, metres. All objects sink
// kSinkM into the floor (and parts of a composite overlap) so that no two
// surfaces are coplanar: the visible surface of the union is well defined.
//
//   tabletop     a textured floor with a box, a cylinder, a sphere, a flat
//                "book" box and a chair (seat, back, four legs), spanning
//                about 0.9 m around center() = (0.03, 0.05, 0.2).
//   textureless  the tabletop geometry with one flat colour per object (still
//                Lambert-shaded): geometry without texture, for hybrid vs
//                photometric-only odometry.
//   floor        the textured floor alone: ICP is unconstrained in-plane,
//                photometric odometry works. center() = (0, 0, 0).
//   wall         a smooth, untextured wall (the plane y = 1, facing -y) with
//                untextured relief (hemispheres, boxes, pipes) on a 0.5 m
//                grid, over an untextured floor, all one colour and unlit
//                (ambient only): the image is constant, so photometric
//                odometry has nothing, while the relief constrains ICP.
//                center() = (0, 1, 1).
//   object       an object scan's conditions (issue 19): a model aeroplane
//                (1 m span, fuselage, wings, engines, tail; textured) hanging
//                at 1.5 m under a textured ceiling at 4.5 m, nothing else.
//                Seen from the "object" path the aeroplane fills ~15% of the
//                image and the ceiling lies beyond a 3 m depth range.
//                center() = (0, 0, 1.5).
//   object-textureless  the same with one flat colour per part.
//   mug, bottle, toy  the objects of handheld scans (handheld.h) alone, in
//                their own frames (centre() = the origin): the reference
//                surfaces of "synth:mug" etc.
#pragma once

#include <string>
#include <vector>

#include "objscan/synth/scene.h"

namespace objscan::synth {

inline constexpr double kSinkM = 0.005;  // how deep objects reach into the floor

// The scene of that name; throws InvalidArgument listing the known names.
Scene make_scene(const std::string& name);
// The known scene names.
std::vector<std::string> scene_names();

}  // namespace objscan::synth
