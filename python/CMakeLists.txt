# The Python package `ehtm`: the pybind11 module _ehtm and the pure-Python
# layer, assembled in build/python/ehtm (PYTHONPATH=build/python) and
# installed by `cmake --install build --component python` into Debian's
# Python (scripts/build.sh does that as root).

# Debian's Python: its packages (numpy, pytest) are what the tests use. Another
# python3 may come first on PATH and lacks them.
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "the Python the package is built for")
find_package(pybind11 2.10 CONFIG REQUIRED)

set(EHTM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/ehtm)
pybind11_add_module(_ehtm bindings.cpp)
target_link_libraries(_ehtm PRIVATE ehtm_experiment ehtm_multibody ehtm_warnings)
ehtm_link_optimised(_ehtm)
set_target_properties(_ehtm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${EHTM_PYTHON_DIR})

file(GLOB EHTM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ehtm/*.py)
add_custom_target(ehtm_python ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${EHTM_PYTHON_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${EHTM_PYTHON_SOURCES} ${EHTM_PYTHON_DIR}
  DEPENDS ${EHTM_PYTHON_SOURCES} _ehtm
  COMMENT "Python package in ${EHTM_PYTHON_DIR}")

execute_process(
  COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('purelib'))"
  OUTPUT_VARIABLE EHTM_PYTHON_PURELIB OUTPUT_STRIP_TRAILING_WHITESPACE)
set(EHTM_PYTHON_INSTALL_DIR ${EHTM_PYTHON_PURELIB} CACHE PATH "where `cmake --install` puts ehtm")
install(TARGETS _ehtm LIBRARY DESTINATION ${EHTM_PYTHON_INSTALL_DIR}/ehtm COMPONENT python)
install(FILES ${EHTM_PYTHON_SOURCES} DESTINATION ${EHTM_PYTHON_INSTALL_DIR}/ehtm COMPONENT python)
# The study runner's command (ehtm/study.py), on PATH after a root install.
install(PROGRAMS ehtm-study DESTINATION bin COMPONENT python)
