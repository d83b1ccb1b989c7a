# The plots' interpreter: the first python3 on the PATH that imports matplotlib (a pyenv or venv
# python3 ahead of Debian's often has none); LAZO_PYTHON overrides it, here or at run time.
set(LAZO_PYTHON "" CACHE FILEPATH "Python 3 with matplotlib for the plots (default: found on PATH)")
if(NOT LAZO_PYTHON)
  string(REPLACE ":" ";" search_dirs "$ENV{PATH}")
  list(APPEND search_dirs /usr/local/bin /usr/bin)
  foreach(dir IN LISTS search_dirs)
    if(EXISTS "${dir}/python3")
      execute_process(COMMAND "${dir}/python3" -c "import matplotlib"
                      RESULT_VARIABLE has_matplotlib OUTPUT_QUIET ERROR_QUIET)
      if(has_matplotlib EQUAL 0)
        set(LAZO_PYTHON "${dir}/python3" CACHE FILEPATH
            "Python 3 with matplotlib for the plots (default: found on PATH)" FORCE)
        break()
      endif()
    endif()
  endforeach()
endif()
if(LAZO_PYTHON)
  message(STATUS "lazo plots: ${LAZO_PYTHON}")
  set(python_default "${LAZO_PYTHON}")
else()
  message(WARNING "No python3 with matplotlib found: plots will fail until python3-matplotlib is "
                  "installed (tools/setup.sh installs it) or LAZO_PYTHON names one")
  set(python_default python3)
endif()

add_library(lazo_paths STATIC install_paths.cpp)
target_include_directories(lazo_paths PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(lazo_paths PRIVATE LAZO_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools"
                           LAZO_FIRMWARE_DIR="${LAZO_FIRMWARE_DIR}"
                           LAZO_PYTHON="${python_default}")
