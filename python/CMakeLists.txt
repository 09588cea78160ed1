# The Python package `adcc` (docs/python.md): pybind11 bindings of the core (Scene, Checker) and
# of adcc::Client, built when pybind11 is found (Debian: pybind11-dev, python3-dev).
#
#   build/python/adcc/          the package, usable in place: PYTHONPATH=build/python python3 -c "import adcc"
#   cmake --install build       installs it into site-packages under CMAKE_INSTALL_PREFIX
#   pip install .               the same through scikit-build-core (pyproject.toml), this file only

# The interpreter: the first python3 on PATH that has numpy (a version manager's shim without
# numpy may come before Debian's python3), unless Python_EXECUTABLE is given.
if(NOT DEFINED Python_EXECUTABLE AND NOT SKBUILD)
  execute_process(
    COMMAND sh -c "for p in $(command -v -a python3 2>/dev/null; which -a python3 2>/dev/null) /usr/bin/python3; do \"$p\" -c 'import numpy' 2>/dev/null && { echo \"$p\"; exit 0; }; done"
    OUTPUT_VARIABLE _adcc_python OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(_adcc_python)
    set(Python_EXECUTABLE "${_adcc_python}" CACHE FILEPATH "Python interpreter of the adcc package")
  endif()
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module QUIET)
set(PYBIND11_FINDPYTHON ON)
if(Python_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(Python_FOUND AND pybind11_FOUND)
  set(_adcc_python_default ON)
else()
  set(_adcc_python_default OFF)
endif()
option(ADCC_BUILD_PYTHON "Build the Python package adcc (needs pybind11)" ${_adcc_python_default})
if(NOT ADCC_BUILD_PYTHON)
  message(STATUS "adcc: Python bindings off (pybind11 or Python development files not found)")
  return()
endif()
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "ADCC_BUILD_PYTHON=ON needs Python 3 development files and pybind11 "
                      "(Debian: python3-dev pybind11-dev python3-pybind11)")
endif()
message(STATUS "adcc: Python bindings for ${Python_EXECUTABLE} (${Python_VERSION}), pybind11 ${pybind11_VERSION}")

# NO_EXTRAS: no link-time optimization of the module (the core is a static library built
# without it; LTO here would only lengthen the link).
pybind11_add_module(adcc_python MODULE NO_EXTRAS src/module.cc src/common.cc src/local.cc src/remote.cc src/plan.cc src/world.cc)
set_target_properties(adcc_python PROPERTIES OUTPUT_NAME _adcc LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/adcc)
target_link_libraries(adcc_python PRIVATE adcc_core adcc_planner adcc_client $<BUILD_INTERFACE:adcc_build_options>)
target_compile_definitions(adcc_python PRIVATE ADCC_SHARED_DIR="${ADCC_SHARED_DIR}")

# The pure-Python files next to the module, so that build/python is the package as installed.
set(ADCC_PYTHON_FILES __init__.py _errors.py _adcc.pyi py.typed)
set(_adcc_py_outputs)
foreach(f ${ADCC_PYTHON_FILES})
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/adcc/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/adcc/${f} ${CMAKE_CURRENT_BINARY_DIR}/adcc/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/adcc/${f})
  list(APPEND _adcc_py_outputs ${CMAKE_CURRENT_BINARY_DIR}/adcc/${f})
endforeach()
add_custom_target(adcc_python_files ALL DEPENDS ${_adcc_py_outputs})
add_dependencies(adcc_python adcc_python_files)

# site-packages under the install prefix: scikit-build-core says where; otherwise the
# interpreter's platlib relative to its prefix (Debian's python3 reads /usr/local/lib/python3.X/dist-packages).
if(SKBUILD)
  set(_adcc_py_dest "${SKBUILD_PLATLIB_DIR}")
else()
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c "import os, sys, sysconfig
p = sysconfig.get_path('platlib')
for base in ('/usr/local', sysconfig.get_config_var('platbase') or sys.prefix):
    if p.startswith(base.rstrip('/') + '/'):
        print(os.path.relpath(p, base)); break
else:
    print('lib/python%d.%d/site-packages' % sys.version_info[:2])"
    OUTPUT_VARIABLE _adcc_py_rel OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(ADCC_PYTHON_INSTALL_DIR "${_adcc_py_rel}" CACHE STRING "Where the adcc package goes, relative to the prefix")
  set(_adcc_py_dest "${ADCC_PYTHON_INSTALL_DIR}")
endif()
install(TARGETS adcc_python LIBRARY DESTINATION ${_adcc_py_dest}/adcc COMPONENT python)
list(TRANSFORM ADCC_PYTHON_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/adcc/ OUTPUT_VARIABLE _adcc_py_sources)
install(FILES ${_adcc_py_sources} DESTINATION ${_adcc_py_dest}/adcc COMPONENT python)

# pytest, one CTest test per file (each collects tests, so pytest's "no tests" exit 5 cannot
# pass for success; tests/python/conftest.py also turns it into a failure).
if(ADCC_BUILD_TESTS AND NOT SKBUILD)
  enable_testing()  # the top level enables it only after this folder (its tests/ come last)
  foreach(t scene check numpy gil plan remote examples world)
    add_test(NAME Python.${t}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python/test_${t}.py)
    set_tests_properties(Python.${t} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTEST_DISABLE_PLUGIN_AUTOLOAD=1;ADCC_CLI=$<TARGET_FILE:adcc>;ADCCD=$<TARGET_FILE:adccd>;MPLBACKEND=Agg")
  endforeach()
  # The daemon tests take DDS domain ids from one small range (tests/python/conftest.py): one at a time.
  set_tests_properties(Python.remote Python.examples PROPERTIES RESOURCE_LOCK adcc_python_dds)
endif()
