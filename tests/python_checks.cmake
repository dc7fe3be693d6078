# The Python tests (pytest) as one ctest entry per check: every top-level `def test_x(` of a
# file becomes `<prefix>.x`, so ctest names what failed. Checks that share an expensive
# scenario (a restart, 50 clients, a sweep) sit in a `class TestX:`, one entry `<prefix>.TestX`
# (pytest then names the failing method). Re-scanned when the file changes.

# An interpreter that has pytest and jsonschema: the one CMake found, else Debian's own
# (python3-pytest, python3-jsonschema from deploy/install-deps.sh).
set(GRANLAB_TEST_PYTHON "" CACHE FILEPATH "Python with pytest and jsonschema for the Python tests")
if(NOT GRANLAB_TEST_PYTHON)
  foreach(candidate ${Python3_EXECUTABLE} /usr/bin/python3)
    execute_process(COMMAND ${candidate} -c "import pytest, jsonschema"
                    RESULT_VARIABLE missing OUTPUT_QUIET ERROR_QUIET)
    if(missing EQUAL 0)
      set(GRANLAB_TEST_PYTHON ${candidate} CACHE FILEPATH
          "Python with pytest and jsonschema for the Python tests" FORCE)
      break()
    endif()
  endforeach()
  if(NOT GRANLAB_TEST_PYTHON)
    message(FATAL_ERROR "no Python with pytest and jsonschema (tried ${Python3_EXECUTABLE} and "
                        "/usr/bin/python3): run deploy/install-deps.sh, or pass "
                        "-DGRANLAB_TEST_PYTHON=<python3 that imports pytest and jsonschema>")
  endif()
endif()

function(granlab_python_checks prefix file)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "TIMEOUT" "LABELS")
  set(path ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(STRINGS ${path} defs REGEX "^(def test_[A-Za-z0-9_]+\\(|class Test[A-Za-z0-9_]+)")
  if(NOT defs)
    message(FATAL_ERROR "${file}: no top-level `def test_...(` or `class Test...` to register")
  endif()
  foreach(def ${defs})
    if(def MATCHES "^def test_([A-Za-z0-9_]+)")
      set(check ${CMAKE_MATCH_1})
      set(node test_${CMAKE_MATCH_1})
    else()
      string(REGEX MATCH "Test[A-Za-z0-9_]+" check "${def}")
      set(node ${check})
    endif()
    add_test(NAME ${prefix}.${check}
      COMMAND ${GRANLAB_TEST_PYTHON} -m pytest -q -c ${CMAKE_CURRENT_SOURCE_DIR}/pytest.ini
              "${path}::${node}" --build-dir ${CMAKE_BINARY_DIR})
    # Label `process`: they run the built programs, which the sanitized build of deploy/test.sh
    # does not build; it skips them by label, not by a list of names.
    set_tests_properties(${prefix}.${check} PROPERTIES ENVIRONMENT PYTHONDONTWRITEBYTECODE=1
                                                       LABELS "process;${arg_LABELS}")
    if(arg_TIMEOUT)
      set_tests_properties(${prefix}.${check} PROPERTIES TIMEOUT ${arg_TIMEOUT})
    endif()
  endforeach()
endfunction()
