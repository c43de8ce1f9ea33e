# python.install: installs the python component into PREFIX and imports the package from there.
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --component python --prefix ${PREFIX}
  RESULT_VARIABLE status)
if(status)
  message(FATAL_ERROR "cmake --install failed: ${status}")
endif()
if(IS_ABSOLUTE ${PACKAGE_DIR})
  set(site ${PACKAGE_DIR})
else()
  set(site ${PREFIX}/${PACKAGE_DIR})
endif()
foreach(file __init__.py)
  if(NOT EXISTS ${site}/papercraft/${file})
    message(FATAL_ERROR "not installed: ${site}/papercraft/${file}")
  endif()
endforeach()
set(ENV{PYTHONPATH} ${site})
execute_process(
  COMMAND ${PYTHON} -c "import papercraft, pathlib, sys; p = pathlib.Path(papercraft.__file__).parent; print(p); sys.exit(0 if p == pathlib.Path(sys.argv[1]) / 'papercraft' and papercraft.Scene('x').name == 'x' else 1)" ${site}
  RESULT_VARIABLE status OUTPUT_VARIABLE where)
if(status)
  message(FATAL_ERROR "the installed package was not the one imported (${where})")
endif()
