# hw_tb_equals_core_*: generate vector files with `quadcheck gen`, evaluate
# them with the host test bench TB and with `quadcheck eval --backend core
# --profile PROFILE`, and require compare.py to find them equal bit for bit
# (words and status) and in the decoded text; then require it to find a
# difference against DIFFERENT_PROFILE (so the comparison can fail).
# Arguments (-D): QUADCHECK TB PROFILE DIFFERENT_PROFILE PYTHON COMPARE DIR.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR})
set(ENV{SOURCE_DATE_EPOCH} 0)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

# The default set (scene, random, bit patterns, specials, edge cases with
# num_quads 0, 50, 51 and negative) and two family sets of several quadrics.
# One set per element; its words separated by '|'.
set(sets
  "default|--seed|11"
  "specials|--family|mixed|--rays|specials|--count|400|--quads-per-vector|4|--seed|3"
  "grazing|--family|mixed|--rays|grazing|--count|300|--quads-per-vector|6|--seed|4")
set(any_differs FALSE)
foreach(s IN LISTS sets)
  string(REPLACE "|" ";" s "${s}")
  list(POP_FRONT s name)
  set(v ${DIR}/${name}.jsonl)
  run(${QUADCHECK} gen --out ${v} ${s})
  run(${TB} ${v} ${DIR}/${name}.tb.jsonl)
  run(${QUADCHECK} eval --in ${v} --out ${DIR}/${name}.core.jsonl --backend core --profile ${PROFILE})
  run(${PYTHON} ${COMPARE} --same-text ${DIR}/${name}.core.jsonl ${DIR}/${name}.tb.jsonl)
  message(STATUS "${name}: ${last_out}")
  # The same vectors under another profile: must differ somewhere (hits with
  # the normal negated), else the comparison proves nothing.
  run(${QUADCHECK} eval --in ${v} --out ${DIR}/${name}.other.jsonl --backend core --profile ${DIFFERENT_PROFILE})
  execute_process(COMMAND ${PYTHON} ${COMPARE} --max-report 1 ${DIR}/${name}.other.jsonl ${DIR}/${name}.tb.jsonl
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 1)
    set(any_differs TRUE)
  elseif(NOT rc EQUAL 0)
    message(FATAL_ERROR "compare against ${DIFFERENT_PROFILE} failed to run (${rc}): ${err}")
  endif()
endforeach()
if(NOT any_differs)
  message(FATAL_ERROR "profile ${DIFFERENT_PROFILE} agreed with the test bench on every set: the comparison has no teeth")
endif()
