# Under TSan, the suite "long_single_solve" (hundreds of iterations on one mesh, single-solver
# numerics) is left out: it took 110 of the stage's 150 s and exercises the same pool code as
# the shorter solves, which still run. The Release and ASan+UBSan builds run it.
if(ARAPEDIT_SANITIZE MATCHES "thread")
  set(solver_tests_args --test-suite-exclude=long_single_solve)
endif()
arapedit_add_test(solver_tests
  SOURCES cotan_weights_test.cpp rotation_fit_test.cpp arap_solver_test.cpp rigid_motion_fit_test.cpp weight_policy_test.cpp arap_cells_test.cpp
          sparse_cholesky_test.cpp supernodal_cholesky_test.cpp supernodal_symbolic_test.cpp
          degenerate_topology_test.cpp vertex_locality_order_test.cpp affine_drag_response_test.cpp
          anderson_acceleration_test.cpp parallel_for_test.cpp
  LIBS arapedit_solver arapedit_amd
  LABELS solver
  ARGS ${solver_tests_args})

# Own binary: it counts malloc itself, to see that Anderson's step allocates nothing.
arapedit_add_test(solver_anderson_allocation_test SOURCES anderson_allocation_test.cpp
  LIBS arapedit_solver LABELS solver)
target_include_directories(solver_anderson_allocation_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# The eight-cell rotation fit: the library's (AVX-512 where the building CPU has it), and the
# same tests on the fit's sources built without the AVX-512 kernel (the fallback every other
# CPU gets, compiled and checked here too).
if(ARAPEDIT_NATIVE_ARCH AND ARAPEDIT_NATIVE_HAS_AVX512)
  target_compile_definitions(solver_tests PRIVATE ARAPEDIT_EXPECT_AVX512_FIT=1)
else()
  target_compile_definitions(solver_tests PRIVATE ARAPEDIT_EXPECT_AVX512_FIT=0)
endif()
arapedit_add_test(solver_rotation_fit_fallback_tests
  SOURCES rotation_fit_test.cpp ${PROJECT_SOURCE_DIR}/src/solver/rotation_fit.cpp
          ${PROJECT_SOURCE_DIR}/src/solver/rotation_fit_x8.cpp
  LIBS Eigen3::Eigen
  LABELS solver)
target_include_directories(solver_rotation_fit_fallback_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(solver_rotation_fit_fallback_tests PRIVATE ARAPEDIT_EXPECT_AVX512_FIT=0)

# Agreement with the CGAL peer (built with the benchmark).
if(TARGET arapedit_peer_cgal)
  arapedit_add_test(solver_cgal_agreement_test
    SOURCES cgal_agreement_test.cpp
    LIBS arapedit_solver arapedit_session arapedit_peer_cgal
    LABELS solver peer)
endif()

# Energy variants beyond the paper (src/solver/energies/).
arapedit_add_test(solver_energies_tests
  SOURCES energies_spokes_rims_test.cpp energies_sr_arap_test.cpp energies_stiffness_test.cpp
          energies_r_ring_test.cpp energies_material_test.cpp energies_distortion_test.cpp
          ring_radius_estimate_test.cpp ring_walker_test.cpp
  LIBS arapedit_solver
  LABELS solver)
if(TARGET arapedit_peer_cgal)
  arapedit_add_test(solver_energies_cgal_test
    SOURCES energies_cgal_test.cpp
    LIBS arapedit_solver arapedit_session arapedit_peer_cgal
    LABELS solver peer)
endif()

# `arapedit deform --ring-radius-auto`: the estimate selects the r-ring energy and reports its
# range; with another energy it is refused.
if(TARGET arapedit)
  set(solver_cli_out ${CMAKE_CURRENT_BINARY_DIR}/output/solver_cli)
  file(MAKE_DIRECTORY ${solver_cli_out})
  add_test(NAME solver_cli_ring_radius_auto
    COMMAND arapedit deform ${PROJECT_SOURCE_DIR}/assets/bar.obj
            --constraints ${PROJECT_SOURCE_DIR}/assets/bar.constraints.txt --ring-radius-auto 0.05
            --iterations 20 -o ${solver_cli_out}/bar.ring_auto.obj)
  set_tests_properties(solver_cli_ring_radius_auto PROPERTIES LABELS solver
    PASS_REGULAR_EXPRESSION "ring radius estimate: target [0-9.e+-]+ \\(0\\.05 of the diagonal\\), r [0-9]+\\.\\.[0-9]+")
  add_test(NAME solver_cli_ring_radius_auto_needs_r_ring
    COMMAND arapedit deform ${PROJECT_SOURCE_DIR}/assets/bar.obj
            --constraints ${PROJECT_SOURCE_DIR}/assets/bar.constraints.txt --ring-radius-auto 0.05
            --energy spokes -o ${solver_cli_out}/never.obj)
  set_tests_properties(solver_cli_ring_radius_auto_needs_r_ring PROPERTIES LABELS solver
    PASS_REGULAR_EXPRESSION "needs --energy r-ring")
  # Past a file-size limit the write fails with the file named, the old output kept and no
  # temporary left (the default SIGXFSZ had killed the process mid-write, leaving one).
  add_test(NAME solver_cli_file_size_limit
    COMMAND sh -c "rm -rf \"$1/fsz\" && mkdir \"$1/fsz\" && cd \"$1/fsz\" && echo old > big.obj && (ulimit -f 20; \"$2\" deform \"$3/bar.obj\" -c \"$3/bar.constraints.txt\" -o big.obj -q 2> ../fsz.err); cat ../fsz.err; grep -q 'big.obj: write failed: File too large' ../fsz.err && [ \"$(cat big.obj)\" = old ] && [ \"$(ls -A)\" = big.obj ] && echo 'refused; old output kept; no temporary left'"
            sh ${solver_cli_out} $<TARGET_FILE:arapedit> ${PROJECT_SOURCE_DIR}/assets)
  set_tests_properties(solver_cli_file_size_limit PROPERTIES LABELS solver
    PASS_REGULAR_EXPRESSION "refused; old output kept; no temporary left")
  # Threads that cannot start (here: address space for their stacks) are an error naming what
  # to change; a partly started pool had ended the process in a hang (joinable threads).
  add_test(NAME solver_cli_thread_limit
    COMMAND sh -c "ulimit -v 600000; exec \"$0\" deform \"$1/bar.obj\" -c \"$1/bar.constraints.txt\" --threads 1024 -q -o \"$2/never.obj\""
            $<TARGET_FILE:arapedit> ${PROJECT_SOURCE_DIR}/assets ${solver_cli_out})
  set_tests_properties(solver_cli_thread_limit PROPERTIES LABELS solver TIMEOUT 60
    PASS_REGULAR_EXPRESSION "cannot start solver thread [0-9]+ of 1024 \\(.*\\): use fewer threads")
  # A session's own energy is not replaced by the estimate's: named, as the energies' other
  # options are (it had solved a material session with r-ring, without a word).
  add_test(NAME solver_cli_ring_radius_auto_of_a_session
    COMMAND arapedit deform --session ${PROJECT_SOURCE_DIR}/assets/bar.session.json --ring-radius-auto 0.05
            -o ${solver_cli_out}/never.obj)
  set_tests_properties(solver_cli_ring_radius_auto_of_a_session PROPERTIES LABELS solver
    PASS_REGULAR_EXPRESSION "--ring-radius-auto needs --energy r-ring; .*bar.session.json's energy is spokes \\(add --energy r-ring to override it"
    FAIL_REGULAR_EXPRESSION "converged|iteration cap")
  add_test(NAME solver_cli_ring_radius_auto_of_a_session_named
    COMMAND arapedit deform --session ${PROJECT_SOURCE_DIR}/assets/bar.session.json --ring-radius-auto 0.05
            --energy r-ring --iterations 5 -o ${solver_cli_out}/bar.session_ring_auto.obj)
  set_tests_properties(solver_cli_ring_radius_auto_of_a_session_named PROPERTIES LABELS solver
    PASS_REGULAR_EXPRESSION "ring radius estimate: target")
  # Option mistakes are named before any work: the option and what it takes; an output the
  # writer would refuse is refused before the solve (no "converged" line).
  function(solver_cli_refuses name expect)
    add_test(NAME solver_cli_refuses_${name}
      COMMAND arapedit deform ${PROJECT_SOURCE_DIR}/assets/bar.obj
              --constraints ${PROJECT_SOURCE_DIR}/assets/bar.constraints.txt ${ARGN})
    set_tests_properties(solver_cli_refuses_${name} PROPERTIES LABELS solver WILL_FAIL FALSE
      PASS_REGULAR_EXPRESSION "${expect}" FAIL_REGULAR_EXPRESSION "converged|iteration cap")
  endfunction()
  solver_cli_refuses(threads_zero "--threads: must be a decimal integer in \\[1, 1024\\], got '0'"
                     --threads 0 -o ${solver_cli_out}/never.obj)
  solver_cli_refuses(tolerance_nan "--tolerance: must be a finite number >= 0, got 'nan'"
                     --tolerance nan -o ${solver_cli_out}/never.obj)
  solver_cli_refuses(iterations_text "--iterations: must be a decimal integer >= 0, got 'abc'"
                     --iterations abc -o ${solver_cli_out}/never.obj)
  # Past ~1e24 the material penalty swamps the cell's energy and the solve "converges" to
  # wrong poses: refused. Numbers are decimal, as in the text files (no hex floats).
  solver_cli_refuses(lambda_huge "--lambda: must be a finite number in \\(0, 1e\\+12\\], got '1e40'"
                     --energy material --lambda 1e40 -o ${solver_cli_out}/never.obj)
  solver_cli_refuses(iterations_octal "--iterations: must be a decimal integer >= 0, got '010'"
                     --iterations 010 -o ${solver_cli_out}/never.obj)
  solver_cli_refuses(tolerance_hex "--tolerance: must be a finite number >= 0, got '0x1p-3'"
                     --tolerance 0x1p-3 -o ${solver_cli_out}/never.obj)
  # An energy's own parameter under another energy would be ignored: named instead.
  solver_cli_refuses(option_of_other_energy "--lambda applies to --energy material only; the energy is spokes"
                     --lambda 3 -o ${solver_cli_out}/never.obj)
  solver_cli_refuses(energy_name "--energy: unknown energy 'SPOKES'" --energy SPOKES -o ${solver_cli_out}/never.obj)
  solver_cli_refuses(output_format "never.stl: deform writes a mesh: name the output \\*.obj, \\*.off or \\*.ply"
                     -o ${solver_cli_out}/never.stl)
  solver_cli_refuses(output_folder "does not exist" -o ${solver_cli_out}/no-such-folder/never.obj)
  solver_cli_refuses(ring_radius_both "--ring-radius and --ring-radius-auto exclude each other"
                     --ring-radius 3 --ring-radius-auto 0.05 -o ${solver_cli_out}/never.obj)
  solver_cli_refuses(ring_radius_max_alone "--ring-radius-max bounds --ring-radius-auto"
                     --ring-radius-max 4 -o ${solver_cli_out}/never.obj)
  # A target whose distance squared overflows is named where it came from, not reported as a
  # non-finite energy.
  file(WRITE ${solver_cli_out}/far.constraints.txt "1\n0 0 1e200 0\n")
  add_test(NAME solver_cli_refuses_far_target
    COMMAND arapedit deform ${PROJECT_SOURCE_DIR}/assets/bar.obj --constraints ${solver_cli_out}/far.constraints.txt
            -o ${solver_cli_out}/never.obj)
  set_tests_properties(solver_cli_refuses_far_target PROPERTIES LABELS solver
    PASS_REGULAR_EXPRESSION "far.constraints.txt:2: the target of vertex 0 is 1e\\+200 from the mesh's centre"
    FAIL_REGULAR_EXPRESSION "converged|iteration cap")
  # A constraints file of none is well formed, but nothing moves: said.
  file(WRITE ${solver_cli_out}/zero.constraints.txt "0\n")
  add_test(NAME solver_cli_warns_of_no_constraints
    COMMAND arapedit deform ${PROJECT_SOURCE_DIR}/assets/bar.obj --constraints ${solver_cli_out}/zero.constraints.txt
            -o ${solver_cli_out}/unmoved.obj)
  set_tests_properties(solver_cli_warns_of_no_constraints PROPERTIES LABELS solver
    PASS_REGULAR_EXPRESSION "zero.constraints.txt: no constraints: nothing moves, and .*unmoved.obj is written as the rest mesh"
    FAIL_REGULAR_EXPRESSION "error")  # every failing exit says "error:" (the pass regex hides the exit code)
  # Results that cannot reach stdout (a full disk) make the command fail.
  add_test(NAME solver_cli_stdout_full
    COMMAND ${CMAKE_COMMAND} -DARAPEDIT=$<TARGET_FILE:arapedit>
            "-DARGS=session|info|${PROJECT_SOURCE_DIR}/assets/bar.session.json"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_stdout_full.cmake)
  set_tests_properties(solver_cli_stdout_full PROPERTIES LABELS solver)
  add_test(NAME solver_cli_stdout_full_no_output
    COMMAND ${CMAKE_COMMAND} -DARAPEDIT=$<TARGET_FILE:arapedit> -DOUTPUT=${solver_cli_out}/stdout_full.obj
            "-DARGS=deform|${PROJECT_SOURCE_DIR}/assets/bar.obj|--constraints|${PROJECT_SOURCE_DIR}/assets/bar.constraints.txt|-o|${solver_cli_out}/stdout_full.obj"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_stdout_full.cmake)
  set_tests_properties(solver_cli_stdout_full_no_output PROPERTIES LABELS solver)
  # deform never replaces its own input (a copy stands in, so a broken check overwrites nothing
  # the project keeps); a signed integer reads as CLI11 read it.
  file(COPY ${PROJECT_SOURCE_DIR}/assets/bar.obj DESTINATION ${solver_cli_out}/victim)
  add_test(NAME solver_cli_refuses_own_input
    COMMAND arapedit deform ${solver_cli_out}/victim/bar.obj
            --constraints ${PROJECT_SOURCE_DIR}/assets/bar.constraints.txt -o ${solver_cli_out}/victim/bar.obj)
  set_tests_properties(solver_cli_refuses_own_input PROPERTIES LABELS solver
    PASS_REGULAR_EXPRESSION "is the input .*bar.obj; name another file" FAIL_REGULAR_EXPRESSION "converged|iteration cap")
  add_test(NAME solver_cli_signed_integer
    COMMAND arapedit deform ${PROJECT_SOURCE_DIR}/assets/bar.obj
            --constraints ${PROJECT_SOURCE_DIR}/assets/bar.constraints.txt --threads +2 --iterations " 2"
            -o ${solver_cli_out}/signed.obj)
  set_tests_properties(solver_cli_signed_integer PROPERTIES LABELS solver
    PASS_REGULAR_EXPRESSION "after 2 iterations")
  # A mistyped subcommand is named as one, not handed to the editor as a file to open (named
  # _cli_ as every test of the command line: the sanitizer stages, which build no CLI, skip them).
  # Usage errors read as every other error and exit with 2, whatever CLI11's own code; a
  # mistyped option is named, not reported as the required one it was meant to be.
  function(solver_cli_usage_error name expect)
    string(REPLACE ";" "|" args "${ARGN}")
    add_test(NAME solver_cli_usage_error_${name}
      COMMAND ${CMAKE_COMMAND} -DARAPEDIT=$<TARGET_FILE:arapedit> "-DARGS=${args}" "-DEXPECT=${expect}"
              -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_usage_error.cmake)
    set_tests_properties(solver_cli_usage_error_${name} PROPERTIES LABELS solver)
  endfunction()
  solver_cli_usage_error(mistyped_option "unknown option or extra argument '--ouput'"
                         deform ${PROJECT_SOURCE_DIR}/assets/bar.obj --ouput ${solver_cli_out}/never.obj)
  solver_cli_usage_error(missing_output "--output is required" deform ${PROJECT_SOURCE_DIR}/assets/bar.obj)
  solver_cli_usage_error(bad_value "--iterations: must be a decimal integer >= 0, got 'abc'"
                         deform ${PROJECT_SOURCE_DIR}/assets/bar.obj --iterations abc -o ${solver_cli_out}/never.obj)
  solver_cli_usage_error(no_session_subcommand
                         "unknown subcommand 'bogus' \\(arapedit session takes import, export-constraints, info, relink\\)"
                         session bogus)
  solver_cli_usage_error(extra_arguments "unknown option or extra argument '--ouput' \\(and 1 more after it\\)"
                         deform ${PROJECT_SOURCE_DIR}/assets/bar.obj -o ${solver_cli_out}/never.obj --ouput x.obj)
  solver_cli_usage_error(option_twice "--iterations: given 2 times; it takes one value"
                         deform ${PROJECT_SOURCE_DIR}/assets/bar.obj -o ${solver_cli_out}/never.obj
                         --iterations 5 --iterations 7)
  # Found after parsing, the same: options that exclude each other, a required combination.
  solver_cli_usage_error(option_of_other_energy "deform: --lambda applies to --energy material only"
                         deform ${PROJECT_SOURCE_DIR}/assets/bar.obj
                         --constraints ${PROJECT_SOURCE_DIR}/assets/bar.constraints.txt --lambda 3
                         -o ${solver_cli_out}/never.obj)
  solver_cli_usage_error(render_without_input "render: give MESH or --session S.json"
                         render -o ${solver_cli_out}/never.png)
  solver_cli_usage_error(render_colour_map "--color-map: unknown colour map 'foo'"
                         render ${PROJECT_SOURCE_DIR}/assets/bar.obj --color-map foo -o ${solver_cli_out}/never.png)
  if(TARGET arapedit_bench)  # a build without the benchmark has no such options
    solver_cli_usage_error(bench_energy "bench: --energy: CGAL has no counterpart of the 'r-ring' energy"
                           bench --smoke --energy r-ring)
    solver_cli_usage_error(bench_mesh_alone "bench: --mesh and --constraints go together"
                           bench --mesh ${PROJECT_SOURCE_DIR}/assets/bar.obj --no-peer)
    solver_cli_usage_error(bench_iterations "--iterations: must be a decimal integer >= 1, got '0'"
                           bench --smoke --no-peer --iterations 0)
  endif()
  add_test(NAME solver_cli_unknown_subcommand COMMAND arapedit deforn ${PROJECT_SOURCE_DIR}/assets/bar.obj)
  set_tests_properties(solver_cli_unknown_subcommand PROPERTIES LABELS solver
    PASS_REGULAR_EXPRESSION "unknown subcommand 'deforn' \\(deform, render, session, bench\\)")
endif()
