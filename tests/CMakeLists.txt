# Tests that are not beside one library: dependency proofs, the harness runners and
# their self-tests, image regressions (tests/render/<name>/) and golden error texts
# (tests/errors/<name>/). Labels: unit, render, error, slow, fuzz.
find_package(Python3 REQUIRED COMPONENTS Interpreter)

# Proof that each dependency does what the renderer relies on (docs/dependencies.md).
ribbon_add_gtest(deps_test LABELS unit
  SOURCES
    deps/osd_test.cpp
    deps/vdb_test.cpp
    deps/embree_test.cpp
    deps/oiio_test.cpp
    deps/ocio_test.cpp
    deps/cgal_test.cpp
  LIBS
    OpenSubdiv::osdCPU OpenVDB::openvdb embree OpenImageIO::OpenImageIO
    OpenColorIO::OpenColorIO CGAL::CGAL)

set(RIBBON_TEST_TOOLS "${CMAKE_CURRENT_SOURCE_DIR}/tools")
set(RIBBON_TEST_ENV
  "RIBBON_BIN=${CMAKE_BINARY_DIR}/bin"
  "RIBBON_IDIFF=${RIBBON_IDIFF}"
  "RIBBON_OIIOTOOL=${RIBBON_OIIOTOOL}"
  "RIBBON_CORPUS=${RIBBON_CORPUS_DIR}"
  "RIBBON_SOURCE=${RIBBON_ROOT}")

# The runners' own tests: an image pair just inside / just outside the thresholds, a
# right and a wrong golden text, and a layer violation the build check must catch.
add_test(NAME harness.selftest
  COMMAND ${Python3_EXECUTABLE} ${RIBBON_TEST_TOOLS}/selftest.py
          --work ${CMAKE_CURRENT_BINARY_DIR}/harness-selftest)
set_tests_properties(harness.selftest PROPERTIES LABELS unit ENVIRONMENT "${RIBBON_TEST_ENV}")

add_test(NAME harness.layer_check_catches_violation
  COMMAND ${CMAKE_COMMAND} -DLAYER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/harness/layers/libshade
          "-DFORBIDDEN=libgeom;libri" -P ${RIBBON_ROOT}/cmake/CheckLayers.cmake)
set_tests_properties(harness.layer_check_catches_violation PROPERTIES
  LABELS unit WILL_FAIL FALSE
  PASS_REGULAR_EXPRESSION "layer violation: libshade must not include.*bad_include.h: #include \"libri/")

# The book's texture, environment and shadow shaders, with maps the test makes itself.
add_test(NAME render.book_map_shaders
  COMMAND ${Python3_EXECUTABLE} ${RIBBON_TEST_TOOLS}/book_maps_test.py
          --work ${CMAKE_CURRENT_BINARY_DIR}/book-maps)
set_tests_properties(render.book_map_shaders PROPERTIES LABELS render
                     ENVIRONMENT "${RIBBON_TEST_ENV}" TIMEOUT 300)

# The book's RIB files render (whole scenes, and fragments read into a scene of the
# test); the ones that cannot are listed with the reason.
add_test(NAME render.book_ribs
  COMMAND ${Python3_EXECUTABLE} ${RIBBON_TEST_TOOLS}/book_ribs_test.py
          --work ${CMAKE_CURRENT_BINARY_DIR}/book-ribs)
set_tests_properties(render.book_ribs PROPERTIES LABELS render
                     ENVIRONMENT "${RIBBON_TEST_ENV}" TIMEOUT 300)

# Two threads give the pixels one gives, on a scene where grids of one primitive reach a
# bucket in a different order every run.
add_test(NAME render.threads_identical
  COMMAND ${Python3_EXECUTABLE} ${RIBBON_TEST_TOOLS}/threads_test.py
          --work ${CMAKE_CURRENT_BINARY_DIR}/threads)
set_tests_properties(render.threads_identical PROPERTIES LABELS render
                     ENVIRONMENT "${RIBBON_TEST_ENV}" TIMEOUT 300)

# The book's ch. 16 plugin shaders through testshade, against the formulas (plugins/rsl).
add_test(NAME plugins.book_shaders
  COMMAND ${Python3_EXECUTABLE} ${RIBBON_TEST_TOOLS}/book_plugins_test.py
          --work ${CMAKE_CURRENT_BINARY_DIR}/book-plugins)
set_tests_properties(plugins.book_shaders PROPERTIES LABELS unit
                     ENVIRONMENT "${RIBBON_TEST_ENV}" TIMEOUT 120)

# One ctest test per image-regression folder and per golden-error folder.
file(GLOB _render_cases LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/render/*")
foreach(dir IN LISTS _render_cases)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/test.cfg")
    get_filename_component(name "${dir}" NAME)
    add_test(NAME render.${name}
      COMMAND ${Python3_EXECUTABLE} ${RIBBON_TEST_TOOLS}/render_test.py ${dir}
              --work ${CMAKE_CURRENT_BINARY_DIR}/render/${name})
    ribbon_case_labels(${dir} render _labels)
    set_tests_properties(render.${name} PROPERTIES LABELS "${_labels}"
                         ENVIRONMENT "${RIBBON_TEST_ENV}" TIMEOUT 300)
  endif()
endforeach()
file(GLOB _error_cases LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/errors/*")
foreach(dir IN LISTS _error_cases)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/test.cfg")
    get_filename_component(name "${dir}" NAME)
    add_test(NAME error.${name}
      COMMAND ${Python3_EXECUTABLE} ${RIBBON_TEST_TOOLS}/golden_test.py ${dir}
              --work ${CMAKE_CURRENT_BINARY_DIR}/errors/${name})
    ribbon_case_labels(${dir} error _labels)
    set_tests_properties(error.${name} PROPERTIES LABELS "${_labels}"
                         ENVIRONMENT "${RIBBON_TEST_ENV}" TIMEOUT 120)
  endif()
endforeach()
