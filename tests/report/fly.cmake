# A fresh run folder: what a previous test run left there must not stand in for this one's.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${DG_RUN} ${SCENARIO} --inproc --out ${OUT} OUTPUT_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "dg-run ${SCENARIO} failed (${rc})")
endif()
