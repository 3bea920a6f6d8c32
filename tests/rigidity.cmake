# rigidity/ tests: hand-built frameworks, FCC crystals, dense-SVD cross-checks, stiffness.
# The dense-SVD cross-check relaxes random packings by gradient descent: slow under ASan.
granpack_add_test(test_rigidity test_rigidity.cpp test_rigidity_stiffness.cpp test_rigidity_moduli.cpp
                  LIBS granpack_rigidity
                  SLOW RigidityFramework.SparseRanksMatchDenseSvdOnRandomPackings)
