# site tests: the generator on a small catalog (pages, links, meshes for the
# viewer, atomic replacement), and site_browser_test.sh, which loads a site of
# reconstructed synthetic scans in headless Chromium (DOM, links, console
# errors, the WebGL viewer, screenshots).
objscan_test(site_test SOURCES site_test.cpp DEPS objscan::site objscan::dataset objscan::io)

add_test(NAME site_browser
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/site_browser_test.sh $<TARGET_FILE:objscan> ${CMAKE_CURRENT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/site_browser)
set_tests_properties(site_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
