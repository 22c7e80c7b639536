# A sequence rendered with 20 ms motion blur along the real fr1_xyz ground truth, tracked by `kazeslam run`:
# every frame tracked (the first is degraded by definition: no features yet), none lost, and the Sim(3) ATE
# under 3 cm; the sequential schedule's trajectory identical to the pipelined one; an overlay per frame,
# or per selected frame.
# Measured: 6.4 mm over the first 3 s (about 0.3 m of hand-held motion); the bound is 10% of the path and
# catches a broken tracker, while render and tracker are deterministic for their seeds.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${KAZESLAM} render --trajectory ${TRAJECTORY} --out ${OUT} --max-frames 90 --exposure 0.02
                RESULT_VARIABLE result ERROR_VARIABLE err OUTPUT_QUIET)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "kazeslam render failed: ${err}")
endif()
execute_process(COMMAND ${KAZESLAM} run --sequence ${OUT} --json --out ${OUT}/pipelined.txt --viz ${OUT}/viz
                        --viz-video ${OUT}/viz/run.avi
                RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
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

# The sequential schedule gives the same trajectory to the last bit.
execute_process(COMMAND ${KAZESLAM} run --sequence ${OUT} --pipeline off --out ${OUT}/sequential.txt
                RESULT_VARIABLE result OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "kazeslam run --pipeline off failed: ${err}")
endif()
file(SHA256 ${OUT}/pipelined.txt pipelined)
file(SHA256 ${OUT}/sequential.txt sequential)
if(NOT pipelined STREQUAL sequential)
  message(FATAL_ERROR "pipelined and sequential trajectories differ")
endif()

# One overlay per frame, and the video.
file(GLOB overlays ${OUT}/viz/frame_*.png)
list(LENGTH overlays overlay_count)
if(NOT overlay_count EQUAL 90 OR NOT EXISTS ${OUT}/viz/run.avi)
  message(FATAL_ERROR "--viz wrote ${overlay_count} overlays (expected 90) or no video")
endif()

# --viz-frames writes only the frames it names: 10, 11, 12 and 0, 40, 80.
execute_process(COMMAND ${KAZESLAM} run --sequence ${OUT} --max-frames 90 --viz ${OUT}/viz_selected
                        --viz-frames 10-12,0-/40 --no-progress
                RESULT_VARIABLE result OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "kazeslam run --viz-frames failed: ${err}")
endif()
file(GLOB selected RELATIVE ${OUT}/viz_selected ${OUT}/viz_selected/frame_*.png)
list(SORT selected)
set(expected frame_000000.png frame_000010.png frame_000011.png frame_000012.png frame_000040.png frame_000080.png)
if(NOT selected STREQUAL expected)
  message(FATAL_ERROR "--viz-frames 10-12,0-/40 wrote ${selected}")
endif()
