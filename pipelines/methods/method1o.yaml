# Method 1o: the moving frame of Method 1 with a constant inlet velocity U (what the authors'
# published Method 1 case files did).
components:
  shaker: {phase: 3.141592653589793}
  gravity: {type: gravity/moving_frame, shaker: shaker, acceleration: [0.0, 0.0, -9.81]}
  inlet: {shaker_velocity_factor: 0.0}
