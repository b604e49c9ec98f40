wheelsoil_add_test(engine_tests LABEL engine
  SOURCES test_contact_law.cpp test_rigid_body.cpp test_neighbors.cpp test_guards.cpp
          test_effects.cpp test_determinism.cpp test_walls.cpp test_checkpoint.cpp test_sleeping.cpp test_sleep_wake_region.cpp test_energy_ledger.cpp
  LIBS dem terra)
