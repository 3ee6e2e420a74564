# The Python module: build/python/stigmergy/ is the package (the .py files copied from python/stigmergy/,
# the extension _stigmergy built here), importable with PYTHONPATH=build/python.
pybind11_add_module(_stigmergy MODULE src/module.cpp src/scenario.cpp src/controllers.cpp src/views.cpp
  src/simulation.cpp src/sweep.cpp src/calibrate.cpp src/toml_dict.cpp)
target_link_libraries(_stigmergy PRIVATE stigmergy_core tomlplusplus::tomlplusplus)
# The engine's own src/ too: src/io/experiment_file.hpp and calibration_file.hpp read a dict as a file's TOML table.
target_include_directories(_stigmergy PRIVATE src ${CMAKE_SOURCE_DIR}/src)
set(STIGMERGY_PYTHON_PACKAGE ${CMAKE_BINARY_DIR}/python/stigmergy)
set_target_properties(_stigmergy PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${STIGMERGY_PYTHON_PACKAGE})
# The engine's symbols (and fmt's, Cairo's wrappers) stay inside the module: nothing but PyInit_ is exported.
target_link_options(_stigmergy PRIVATE -Wl,--exclude-libs,ALL)

# Where the interpreter the module was built for finds numpy and pandas (Debian's python3-numpy and
# python3-pandas: /usr/lib/python3/dist-packages): another CPython of the same version, such as a pyenv
# build that does not look there, is pointed at it by the package (python/stigmergy/__init__.py).
execute_process(COMMAND ${Python_EXECUTABLE} -c
  "import os, numpy; print(os.path.dirname(os.path.dirname(numpy.__file__)), end='')"
  OUTPUT_VARIABLE STIGMERGY_PYTHON_PACKAGES RESULT_VARIABLE numpy_found ERROR_QUIET)
if(NOT numpy_found EQUAL 0)
  message(WARNING "${Python_EXECUTABLE} has no numpy: the Python module needs python3-numpy (make deps)")
  set(STIGMERGY_PYTHON_PACKAGES "")
endif()
execute_process(COMMAND ${Python_EXECUTABLE} -c "import sys; print(sys.implementation.cache_tag, end='')"
  OUTPUT_VARIABLE STIGMERGY_PYTHON_TAG)
configure_file(stigmergy/_build.py.in ${STIGMERGY_PYTHON_PACKAGE}/_build.py @ONLY)

file(GLOB STIGMERGY_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stigmergy/*.py
  ${CMAKE_CURRENT_SOURCE_DIR}/stigmergy/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/stigmergy/py.typed)
set(copied "")
foreach(f ${STIGMERGY_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  add_custom_command(OUTPUT ${STIGMERGY_PYTHON_PACKAGE}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${f} ${STIGMERGY_PYTHON_PACKAGE}/${name}
    DEPENDS ${f} COMMENT "Python package: ${name}" VERBATIM)
  list(APPEND copied ${STIGMERGY_PYTHON_PACKAGE}/${name})
endforeach()
add_custom_target(stigmergy_python_package ALL DEPENDS ${copied})
add_dependencies(_stigmergy stigmergy_python_package)

if(STIGMERGY_BUILD_TESTS)
  # pytest (Debian's python3-pytest) with the interpreter the module was built for: the whole of python/tests in
  # one process, since starting Python with numpy and pandas costs more than most of the tests (one CTest test
  # per file took 4x as long); pytest's output names the failing file and test.
  set(python_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "STIGMERGY_BINARY=$<TARGET_FILE:stigmergy>"
    "STIGMERGY_SOURCE_DIR=${CMAKE_SOURCE_DIR}" "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg")
  add_test(NAME Python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider -rfE ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(Python.pytest PROPERTIES ENVIRONMENT "${python_env}" TIMEOUT 300)
  # The examples, as users run them (quick settings).
  add_test(NAME Python.example.random_walk
    COMMAND ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/examples/random_walk.py --seeds 1 2 --minutes 3)
  add_test(NAME Python.example.notebook
    COMMAND ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/examples/notebook.py --seeds 3 --max-minutes 20
      --out ${CMAKE_BINARY_DIR}/python-notebook)
  set_tests_properties(Python.example.random_walk Python.example.notebook PROPERTIES ENVIRONMENT "${python_env}"
    TIMEOUT 300)
  # The issue's promise, literally: `PYTHONPATH=build/python python3 -c "import stigmergy"` with whatever
  # python3 is first on PATH (a pyenv CPython of the same version finds Debian's numpy through the package).
  add_test(NAME Python.import_with_path_python3
    COMMAND /usr/bin/env python3 -c
      "import stigmergy, numpy, pandas; s = stigmergy.Simulation(controller='random', seed=3); o = s.run(max_minutes=1); assert len(o.minutes) == 2, o.minutes; print(stigmergy.__file__, numpy.__file__)")
  set_tests_properties(Python.import_with_path_python3 PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    TIMEOUT 60)
endif()
