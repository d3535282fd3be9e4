# hw_run_csim_script: the plumbing of hw/vitis/run_csim.sh, without Vitis.
#  1. vitis_hls not on PATH: exit 2, one line saying so.
#  2. a stand-in `vitis_hls` on PATH (written here) that checks it is called
#     as `vitis_hls -f .../csim.tcl` with QC_VECTORS / QC_RESULTS absolute,
#     then does what csim_design would, by running the host test bench: the
#     script must produce the result file, and with --expect pass against
#     `quadcheck eval --profile csim-lp64` and fail (1) against lp64-odd.
# It says nothing about Vitis itself (docs/hardware.md).
# Arguments (-D): SCRIPT TB QUADCHECK BASH DIR.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR}/bin)

execute_process(COMMAND ${CMAKE_COMMAND} -E env PATH=${DIR}/bin ${BASH} ${SCRIPT} a.jsonl b.jsonl
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "^run_csim.sh: vitis_hls is not on PATH[^\n]*\n$")
  message(FATAL_ERROR "without vitis_hls: exit ${rc}, stderr [${err}]")
endif()

file(WRITE ${DIR}/bin/vitis_hls "#!${BASH}
[ \"$1\" = -f ] && [ \"\${2##*/}\" = csim.tcl ] && [ -f \"$2\" ] || { echo \"bad arguments: $*\" >&2; exit 9; }
case \"$QC_VECTORS$QC_RESULTS\" in /*/*) ;; *) echo 'paths not absolute' >&2; exit 9 ;; esac
exec ${TB} --backend \"$QC_BACKEND\" \"$QC_VECTORS\" \"$QC_RESULTS\"
")
file(CHMOD ${DIR}/bin/vitis_hls PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)

set(ENV{SOURCE_DATE_EPOCH} 0)
execute_process(COMMAND ${QUADCHECK} gen --out ${DIR}/v.jsonl --family mixed --rays specials --count 200
  --quads-per-vector 3 RESULT_VARIABLE rc)
execute_process(COMMAND ${QUADCHECK} eval --in ${DIR}/v.jsonl --out ${DIR}/core.jsonl --profile csim-lp64 RESULT_VARIABLE rc2 ERROR_QUIET)
execute_process(COMMAND ${QUADCHECK} eval --in ${DIR}/v.jsonl --out ${DIR}/odd.jsonl --profile lp64-odd RESULT_VARIABLE rc3 ERROR_QUIET)
if(NOT rc EQUAL 0 OR NOT rc2 EQUAL 0 OR NOT rc3 EQUAL 0)
  message(FATAL_ERROR "quadcheck gen/eval failed")
endif()

set(path "${DIR}/bin:$ENV{PATH}")
execute_process(COMMAND ${CMAKE_COMMAND} -E env PATH=${path} ${BASH} ${SCRIPT} ${DIR}/v.jsonl ${DIR}/r.jsonl
  --work ${DIR}/work --expect ${DIR}/core.jsonl RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT EXISTS ${DIR}/r.jsonl OR NOT out MATCHES "bit-identical")
  message(FATAL_ERROR "with the stand-in: exit ${rc}\n${out}\n${err}")
endif()
file(STRINGS ${DIR}/r.jsonl second LIMIT_COUNT 2)
if(NOT second MATCHES "\"backend\":\"vitis-csim\"")
  message(FATAL_ERROR "backend is not vitis-csim: ${second}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env PATH=${path} ${BASH} ${SCRIPT} ${DIR}/v.jsonl ${DIR}/r2.jsonl
  --work ${DIR}/work --expect ${DIR}/odd.jsonl RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 1)
  message(FATAL_ERROR "--expect against lp64-odd: exit ${rc} (want 1)\n${out}\n${err}")
endif()
