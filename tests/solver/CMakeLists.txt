arapedit_add_test(solver_tests
  SOURCES cotan_weights_test.cpp rotation_fit_test.cpp arap_solver_test.cpp weight_policy_test.cpp
          sparse_cholesky_test.cpp degenerate_topology_test.cpp
  LIBS arapedit_solver
  LABELS solver)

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
          ring_radius_estimate_test.cpp
  LIBS arapedit_solver
  LABELS solver)
if(TARGET arapedit_peer_cgal)
  arapedit_add_test(solver_energies_cgal_test
    SOURCES energies_cgal_test.cpp
    LIBS arapedit_solver arapedit_session arapedit_peer_cgal
    LABELS solver peer)
endif()
