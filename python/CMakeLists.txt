# SPDX-License-Identifier: MIT
# The Python module: `import polyvol` (a package: polyvol/__init__.py over the pybind11
# extension polyvol/_core), built into <build>/python/polyvol so that PYTHONPATH=<build>/python
# imports it from the build tree; its pytest tests run under CTest.
if(POLYVOL_SANITIZE)
  # An ASan-instrumented extension cannot be loaded into the system's (uninstrumented) python.
  message(STATUS "polyvol: the Python module and its tests are off under POLYVOL_SANITIZE")
  return()
endif()

# Debian's interpreter: it has numpy and vtk (a pyenv python3 earlier on PATH does not).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter for the polyvol module")
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

pybind11_add_module(polyvol_python MODULE
  src/module.cpp
  src/arrays.cpp
  src/grid.cpp
  src/scene.cpp
  src/transfer_function.cpp
  src/files.cpp)
target_link_libraries(polyvol_python PRIVATE polyvol::pipeline polyvol_warnings)
set(polyvol_python_dir ${CMAKE_CURRENT_BINARY_DIR}/polyvol)
set_target_properties(polyvol_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${polyvol_python_dir})
if(TARGET polyvol-tetgen)
  add_dependencies(polyvol_python polyvol-tetgen)  # polyvol.tetrahedralize of surfaces runs it
endif()

# The pure-Python part and the stubs beside the extension, so the build tree imports.
set(polyvol_python_files __init__.py _vtk.py _image.py __init__.pyi _core.pyi py.typed)
set(polyvol_python_copies)
foreach(f IN LISTS polyvol_python_files)
  add_custom_command(OUTPUT ${polyvol_python_dir}/${f}
                     COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/polyvol/${f} ${polyvol_python_dir}/${f}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/polyvol/${f})
  list(APPEND polyvol_python_copies ${polyvol_python_dir}/${f})
endforeach()
add_custom_target(polyvol_python_files ALL DEPENDS ${polyvol_python_copies})
add_dependencies(polyvol_python polyvol_python_files)

# cmake --install <build> --component python: into the interpreter's site-packages
# (/usr/local/lib/python3.11/dist-packages on Debian), or POLYVOL_PYTHON_INSTALL_DIR.
if(NOT DEFINED POLYVOL_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE polyvol_platlib OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(POLYVOL_PYTHON_INSTALL_DIR ${polyvol_platlib} CACHE PATH "Where cmake --install puts the polyvol package")
endif()
install(TARGETS polyvol_python LIBRARY DESTINATION ${POLYVOL_PYTHON_INSTALL_DIR}/polyvol COMPONENT python)
list(TRANSFORM polyvol_python_files PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/polyvol/ OUTPUT_VARIABLE polyvol_python_sources)
install(FILES ${polyvol_python_sources} DESTINATION ${POLYVOL_PYTHON_INSTALL_DIR}/polyvol COMPONENT python)

if(POLYVOL_BUILD_TESTS)
  # Fails (does not skip) when the module does not import: the tests import it at the top.
  set(polyvol_python_env
      PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}
      POLYVOL_CLI=$<TARGET_FILE:polyvol>
      POLYVOL_DATA=${PROJECT_SOURCE_DIR}/examples/data
      MPLBACKEND=Agg)
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_pytest PROPERTIES ENVIRONMENT "${polyvol_python_env}" TIMEOUT 600)
  foreach(example bluntfin vtk_roundtrip)
    add_test(NAME python_example_${example}
             COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/${example}.py
                     ${CMAKE_CURRENT_BINARY_DIR}/example_out)
    set_tests_properties(python_example_${example} PROPERTIES ENVIRONMENT "${polyvol_python_env}")
  endforeach()
endif()
