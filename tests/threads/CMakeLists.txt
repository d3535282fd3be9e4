# tests/threads - the threaded jobs (judge with both bound methods, invsqrt,
# eval's batch core)
# on small inputs with 1 and 4 threads, outputs compared byte for byte.
# Label tsan: the tsan preset runs exactly these (and test_invsqrt) under
# ThreadSanitizer; the other builds run them as cheap unit tests.
foreach(job judge invsqrt eval)
  add_test(NAME threaded_${job}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/threaded_jobs.sh $<TARGET_FILE:quadcheck>
                   ${CMAKE_CURRENT_BINARY_DIR}/${job} ${job})
  set_tests_properties(threaded_${job} PROPERTIES LABELS "unit;tsan" TIMEOUT 900)
endforeach()
