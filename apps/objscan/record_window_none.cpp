// objscan record in a build without GLFW, OpenGL or Dear ImGui: no window.
#include "objscan/core/error.h"
#include "record_app.h"

namespace objscan::cli {

int run_record_window(const RecordArgs&, capture::Session&, RunReport&) {
  throw IoError(
      "this objscan was built without a window (GLFW, OpenGL or Dear ImGui were not found: install libglfw3-dev "
      "libgl-dev libimgui-dev and rebuild); record with --no-window");
}

}  // namespace objscan::cli
