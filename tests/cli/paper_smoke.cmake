# End-to-end run of `tunebench paper` with a tiny budget; checks that every output exists and that the
# tables carry their columns and units.
#   cmake -DEXE=tunebench -DOUT=dir -P paper_smoke.cmake
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${EXE} paper --out ${OUT} --seeds 2 --no-plots
                        --stage1-solver firefly:preset=paper,max_generations=2
                        --solver firefly:preset=paper,max_generations=2
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "tunebench paper failed (${status})\n${out}\n${err}")
endif()
foreach(f table1.md table1.csv table1.tex table2.md table2.csv table2.tex runs.csv report.md command.txt
          fig4_position_tracking.csv fig5_acceleration.csv fig6_position_error.csv fig7_desired_actual.csv
          fig8_control_signal.csv runs/stage1_seed1.json runs/stage2_seed2.json)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "missing output ${OUT}/${f}")
  endif()
endforeach()
file(READ ${OUT}/table2.csv t2)
foreach(pattern "Empirical gains \\[10\\] \\(ours\\)" "Optimized gains \\(ours\\)" "Optimized \\(paper\\)"
                "Maximum trajectory tracking error \\[m\\]" "RMS control signal \\[V\\]" "Kd \\[N s/m\\]")
  if(NOT t2 MATCHES "${pattern}")
    message(FATAL_ERROR "table2.csv lacks '${pattern}':\n${t2}")
  endif()
endforeach()
file(READ ${OUT}/table1.csv t1)
foreach(pattern "Max flow chamber A" "\\[m\\^3/s\\]" "Max acceleration" "\\[m/s\\^2\\]" "Max position q \\[m\\]")
  if(NOT t1 MATCHES "${pattern}")
    message(FATAL_ERROR "table1.csv lacks '${pattern}':\n${t1}")
  endif()
endforeach()
file(STRINGS ${OUT}/fig6_position_error.csv fig6)
list(LENGTH fig6 rows)
list(GET fig6 0 header)
if(NOT header STREQUAL "t_s,e_empirical_m,e_optimized_m" OR NOT rows EQUAL 6002)
  message(FATAL_ERROR "fig6 CSV: header '${header}', ${rows} lines (expected 6001 samples + header)")
endif()
file(READ ${OUT}/table2.tex tex)
if(NOT tex MATCHES "\\\\begin\\{tabular\\}" OR NOT tex MATCHES "\\\\toprule")
  message(FATAL_ERROR "table2.tex is not a booktabs table")
endif()
# The contents: Table II against the per-seed data of runs.csv, the reduction recomputed, Figure 4's
# reference against the poly7 definition, Figure 6 against runs.csv, runs/ against runs.csv.
execute_process(COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/check_outputs.py paper ${OUT}
                RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "paper outputs do not check out:\n${out}\n${err}")
endif()
