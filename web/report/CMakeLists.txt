# dg-report's viewer (report.js, inlined into every report.html) and Foxglove's JSON schemas for its
# MCAP export, into build/share/deformguide, from the npm packages pinned by package-lock.json.
# npm ci installs into the build tree, so the source tree stays clean; it needs the npm registry
# or npm's cache. The same node_modules hold the browser and MCAP test tools (tests/report).
find_program(NPM npm REQUIRED)
find_program(NODE node REQUIRED)
set(web ${PROJECT_BINARY_DIR}/web/report)
set(share ${PROJECT_BINARY_DIR}/share/deformguide)
set(DG_NODE_MODULES ${web}/node_modules PARENT_SCOPE)

add_custom_command(OUTPUT ${web}/npm-ci.stamp
  COMMAND ${CMAKE_COMMAND} -E make_directory ${web}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${web}
  COMMAND ${NPM} ci --prefix ${web} --prefer-offline --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${web}/npm-ci.stamp
  DEPENDS package.json package-lock.json
  COMMENT "npm ci (web/report)")

file(GLOB viewer_sources CONFIGURE_DEPENDS src/*.js src/*.css)
# NODE_PATH: the sources stay in the tree and import from the build tree's node_modules.
add_custom_command(OUTPUT ${share}/report.js
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${web}/node_modules ${web}/node_modules/.bin/esbuild
    ${CMAKE_CURRENT_SOURCE_DIR}/src/main.js --bundle --minify --format=iife --target=es2020 --loader:.css=text
    --log-level=warning --outfile=${share}/report.js
  DEPENDS ${viewer_sources} ${web}/npm-ci.stamp
  COMMENT "esbuild report.js")

add_custom_command(OUTPUT ${share}/foxglove/SceneUpdate.json ${share}/foxglove/PointCloud.json
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${web}/node_modules ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/schemas.cjs ${share}
  DEPENDS schemas.cjs ${web}/npm-ci.stamp
  COMMENT "Foxglove schemas")

add_custom_target(dg_report_web ALL DEPENDS ${share}/report.js ${share}/foxglove/SceneUpdate.json
  ${share}/foxglove/PointCloud.json)
