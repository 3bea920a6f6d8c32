# rigidity/ tests: hand-built frameworks, FCC crystals, dense-SVD cross-checks, stiffness.
granpack_add_test(test_rigidity test_rigidity.cpp test_rigidity_stiffness.cpp test_rigidity_moduli.cpp
                  LIBS granpack_rigidity)
