// The site's own files (src/objscan/site/assets/), compiled in (assets.cpp
// is generated from them by CMake), so the binary needs nothing installed
// beside it except three.js.
#pragma once

#include <string_view>

namespace objscan::site {

std::string_view viewer_js();  // assets/viewer.js: the mesh viewer on three.js
std::string_view style_css();  // assets/style.css

}  // namespace objscan::site
