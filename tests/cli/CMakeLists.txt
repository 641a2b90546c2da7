# Smoke runs of the tunebench program: each checks the exit status and the output.
function(tunebench_cli_test name exit match)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} "-DCMD=$<TARGET_FILE:tunebench>;${ARGN}" -DEXIT=${exit} "-DMATCH=${match}"
                   -DWORKDIR=${CMAKE_CURRENT_BINARY_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)
endfunction()

tunebench_cli_test(list_solvers 0 "firefly:preset=none,variant=sequential" list solvers)
tunebench_cli_test(list_problems 0 "pressure_vessel:discrete=false" list problems)
tunebench_cli_test(solve_json 0 "\"status\": \"success\".*\"stop_reason\": \"max_generations\""
                   solve --problem sphere:dim=3 --solver firefly:max_generations=20 --seed 1 --json)
tunebench_cli_test(solve_summary_budget 0 "stop reason  max_evaluations"
                   solve --problem spring --solver firefly --seed 2 --budget 500)
tunebench_cli_test(solve_save 0 "saved        solve_save.json"
                   solve --problem sphere:dim=2 --solver firefly:max_generations=5 --save solve_save.json)
tunebench_cli_test(error_unknown_solver 2 "unknown solver 'fireflyy'; valid solvers: firefly"
                   solve --problem sphere --solver fireflyy)
tunebench_cli_test(error_unknown_problem 2 "unknown problem 'sphre'; valid problems: sphere, rosenbrock"
                   solve --problem sphre --solver firefly)
tunebench_cli_test(error_unknown_key 2 "unknown option 'popsize'; valid options: preset, variant, population"
                   solve --problem sphere --solver firefly:popsize=3)
tunebench_cli_test(error_bad_value 2 "option 'dim' = 0 is out of range; allowed: >= 1"
                   solve --problem sphere:dim=0 --solver firefly)
tunebench_cli_test(error_bad_type 2 "option 'alpha0' expects a real number, got 'big'"
                   solve --problem sphere --solver firefly:alpha0=big)
tunebench_cli_test(error_unknown_list 2 "unknown category 'solverz'; allowed: solvers, problems" list solverz)

add_test(NAME cli.paper_end_to_end
         COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:tunebench> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/paper_smoke
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/paper_smoke.cmake)
tunebench_cli_test(paper_bad_seeds 2 "seeds" paper --seeds 0 --out paper_bad)
tunebench_cli_test(paper_bad_solver 2 "unknown solver 'nosuch'" paper --solver nosuch --out paper_bad2)

# simulate / trajectory / table1 (issues 3 and 4): outputs and errors.
tunebench_cli_test(simulate_json 0 "\"max_error_m\".*\"rms_error_m\".*\"sim_seconds\""
                   simulate --trajectory poly7 --gains 200,5000,150 --json)
tunebench_cli_test(simulate_csv 0 "max \\|e\\|" simulate --gains 46.01,3891.38,335.96 --csv sim.csv)
tunebench_cli_test(simulate_bad_key 2 "unknown option 'plant.Fcc'; valid options: plant.A1" simulate --set plant.Fcc=3)
tunebench_cli_test(simulate_bad_gains 2 "expected KP,KD,LAMBDA" simulate --gains 1,2)
tunebench_cli_test(simulate_bad_trajectory 2 "allowed: poly7, tch" simulate --trajectory nosuch)
tunebench_cli_test(trajectory_poly7_json 0 "\"max_abs_v_ms\": 0.065625" trajectory --poly7 --json)
tunebench_cli_test(trajectory_bad_h 2 "expected 17" trajectory --h 1,2)
tunebench_cli_test(trajectory_nonpositive_h 2 "h\\[0\\]"
                   trajectory --h -1,0.35,0.35,0.35,0.35,0.35,0.35,0.35,0.35,0.35,0.35,0.35,0.35,0.35,0.35,0.35,0.35)
tunebench_cli_test(table1_uniform 0 "Max acceleration"
                   table1 --h 0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826,0.35294117647058826 --out table1_out)

# `tunebench paper` with its defaults reproduces the committed results/paper (Tables I and II) within
# 1e-4 relative, the accuracy the simulation claims in the paper's box, and the README shows the
# committed Table II: a change that moves the numbers must regenerate results/paper and the README.
add_test(NAME cli.paper_reproduces_committed_results
         COMMAND bash -c "rm -rf paper_regression && '$<TARGET_FILE:tunebench>' paper --out paper_regression --no-plots > paper_regression.log 2>&1 || { cat paper_regression.log; exit 1; }; /usr/bin/python3 '${CMAKE_CURRENT_SOURCE_DIR}/compare_tables.py' paper_regression '${PROJECT_SOURCE_DIR}/results/paper' --rtol 1e-4 --readme '${PROJECT_SOURCE_DIR}/README.md'"
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(cli.paper_reproduces_committed_results PROPERTIES LABELS slow TIMEOUT 600)
# Gradient solvers and adapters (issue 9): the evaluate command, the NLopt algorithm list, refusals.
tunebench_cli_test(list_solvers_nlopt_algorithms 0 "algorithm  \\(one of GN_DIRECT\\|.*LD_SLSQP.*\\|GN_ESCH"
                   list solvers --details)
tunebench_cli_test(list_problems_features 0 "servo.stage1.*\\[derivatives\\]" list problems)
tunebench_cli_test(evaluate_gradient_json 0 "\"f\": 16.0.*\"derivatives\": \"model.*\"gradient\": \\[[^]]*12.0"
                   evaluate --problem hs071 --x 1,5,5,1 --gradient --json)
# Stage 2's gradient comes from the model (AD through the simulation); the finite-difference fallback
# for models without derivatives is covered by the core unit tests.
tunebench_cli_test(evaluate_stage2_gradient 0 "derivatives  model \\(evaluate_with_derivatives\\)"
                   evaluate --problem servo.stage2:trajectory=poly7 --x 200,4000,150 --gradient)
tunebench_cli_test(evaluate_out_of_bounds 2 "N_coils = 16 is outside its bounds \\[2, 15\\]"
                   evaluate --problem spring --x 0.05,0.3,16)
tunebench_cli_test(evaluate_wrong_count 2 "2 values, but problem 'hs071' has 4 variables" evaluate --problem hs071 --x 1,2)
tunebench_cli_test(solve_ipopt 0 "Ipopt Solve_Succeeded" solve --problem hs071 --solver ipopt:start=problem)
tunebench_cli_test(solve_epigraph_slsqp 0 "status       success"
                   solve --problem servo.stage1:form=epigraph --solver nlopt:algorithm=LD_SLSQP --seed 1)
tunebench_cli_test(error_nlopt_no_constraints 2 "equality constraints: LN_COBYLA"
                   solve --problem hs071 --solver nlopt:algorithm=LD_LBFGS)
tunebench_cli_test(error_ceres_no_residuals 2 "which Ceres serves: sphere, rosenbrock, servo.stage2"
                   solve --problem spring --solver ceres)
