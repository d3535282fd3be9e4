# quadcheck::reports - tallies and tables the jobs print and write.
file(GLOB QUADCHECK_REPORTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(quadcheck_reports STATIC ${QUADCHECK_REPORTS_SOURCES})
add_library(quadcheck::reports ALIAS quadcheck_reports)
target_include_directories(quadcheck_reports PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(quadcheck_reports PUBLIC quadcheck::core
                      PRIVATE nlohmann_json::nlohmann_json quadcheck_warnings)
target_link_libraries(quadcheck_reports PUBLIC quadcheck::vectors)

# Plots (plot.hpp): the python3 that can import matplotlib (Debian's
# python3-matplotlib). The first python3 on PATH may be another build without
# Debian's modules, so Debian's own is tried next. Without one the build still
# works and every plotting job fails loudly, naming the package.
if(NOT QUADCHECK_PLOT_PYTHON)
  find_program(_qc_py_path NAMES python3 NO_CACHE)
  find_program(_qc_py_system NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH NO_CACHE)
  foreach(_qc_py IN ITEMS ${_qc_py_path} ${_qc_py_system})
    execute_process(COMMAND ${_qc_py} -c "import matplotlib, numpy" RESULT_VARIABLE _qc_py_rc
                    OUTPUT_QUIET ERROR_QUIET)
    if(_qc_py_rc EQUAL 0)
      set(QUADCHECK_PLOT_PYTHON ${_qc_py} CACHE FILEPATH "python3 with matplotlib, for reports/plot")
      break()
    endif()
  endforeach()
  if(NOT QUADCHECK_PLOT_PYTHON)
    message(WARNING "no python3 imports matplotlib: `quadcheck report`, `campaign` and `sweep` will fail "
                    "until python3-matplotlib is installed (scripts/install-deps.sh)")
  endif()
endif()
target_compile_definitions(quadcheck_reports PRIVATE
  QUADCHECK_PLOT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/plot"
  $<$<BOOL:${QUADCHECK_PLOT_PYTHON}>:QUADCHECK_PLOT_PYTHON="${QUADCHECK_PLOT_PYTHON}">)
