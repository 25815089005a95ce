# Method 1 (paper Table 2): the moving frame. Gravity oscillates, nothing moves.
# The paper writes g(t) = -9.81 - (2 pi f)^2 A sin(2 pi f t). In the frame of a shaker at
# delta(t) = A sin(2 pi f t + phase) the frame's gravity is -9.81 - delta'' = -9.81 + A w^2 sin(wt +
# phase), so the paper's formula is the shaker at phase = pi (docs/CASE.md, "sign of the gravity term").
# The inlet, fixed in the lab, moves with -delta' relative to the frame: U - delta'(t), which at
# phase = pi is U + 2 pi f A cos(2 pi f t). The paper's Table 3 prints U - 2 pi f A cos(2 pi f t),
# the same physics for a shaker at phase 0; deriving both from one shaker keeps gravity and inlet
# consistent, which the table's pair of formulas is not.
components:
  shaker: {phase: 3.141592653589793}
  gravity: {type: gravity/moving_frame, shaker: shaker, acceleration: [0.0, 0.0, -9.81]}
  inlet: {shaker_velocity_factor: -1.0}
