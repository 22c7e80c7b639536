# A sequence rendered with 20 ms motion blur along the real fr1_xyz ground truth, tracked by `kazeslam run`:
# every frame tracked (the first is degraded by definition: no features yet), none lost, and the Sim(3) ATE
# under 3 cm. Measured: 6.1 mm over the first 3 s (about 0.3 m of hand-held motion); the bound is 10% of the
# path and catches a broken tracker, while render and tracker are deterministic for their seeds.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${KAZESLAM} render --trajectory ${TRAJECTORY} --out ${OUT} --max-frames 90 --exposure 0.02
                RESULT_VARIABLE result ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "kazeslam render failed: ${err}")
endif()
execute_process(COMMAND ${KAZESLAM} run --sequence ${OUT} --json RESULT_VARIABLE result OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "kazeslam run failed: ${err}")
endif()
message(STATUS "${out}")
string(JSON frames GET "${out}" frames)
string(JSON tracked GET "${out}" tracked_frames)
string(JSON lost GET "${out}" lost_frames)
string(JSON ate GET "${out}" ate_sim3_rmse)
if(NOT frames EQUAL 90 OR tracked LESS 89 OR NOT lost EQUAL 0)
  message(FATAL_ERROR "tracking: ${frames} frames, ${tracked} tracked, ${lost} lost")
endif()
if(ate GREATER_EQUAL 0.03)
  message(FATAL_ERROR "Sim(3) ATE ${ate} m is not below 0.03 m")
endif()
