# Tolerances for diffing the methods' probe outputs against tests/regression/reference.
# The references were made on the CI machine kind with one thread; a rebuild with the same
# compiler reproduces them bitwise, so these bounds only absorb differences in the last bits
# from compiler or library versions (a relative 1e-9 is a thousand times above round-off in the
# sums involved, and a million times below any change of physics worth noticing).
default: {rtol: 1.0e-9, atol: 1.0e-14}
datasets:
  # Kinetic energy starts at zero and is a sum of tiny terms: compare it absolutely as well.
  "/monitors/bed_kinetic_energy": {rtol: 1.0e-8, atol: 1.0e-16}
  # Gas velocities near zero in dead corners.
  "/points/*": {rtol: 1.0e-9, atol: 1.0e-12}
