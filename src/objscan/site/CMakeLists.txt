# site: the static web site of a catalog (pages, thumbnails, meshes simplified
# for the browser, a three.js viewer). Its own assets are compiled in: CMake
# writes assets.cpp from assets/*.js and *.css (reconfigured when they change).
set(OBJSCAN_SITE_ASSETS ${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer.js ${CMAKE_CURRENT_SOURCE_DIR}/assets/style.css)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${OBJSCAN_SITE_ASSETS})
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/assets/viewer.js OBJSCAN_VIEWER_JS)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/assets/style.css OBJSCAN_STYLE_CSS)
configure_file(assets.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/assets.cpp @ONLY)
objscan_library(site
  SOURCES ${CMAKE_CURRENT_BINARY_DIR}/assets.cpp html.cpp pages.cpp site.cpp site_data.cpp web_mesh.cpp
  PUBLIC_DEPS objscan::dataset objscan::inspect objscan::core
  PRIVATE_DEPS objscan::io nlohmann_json::nlohmann_json)
