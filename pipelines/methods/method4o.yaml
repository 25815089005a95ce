# Method 4o: Method 4 with the inlet moving with the distributor, U + delta'(t). The side walls
# slide for the particles only, as in the paper's case files (see method4.yaml).
components:
  distributor: {motion: shaker}
  plate: {motion: shaker}
  box: {side_motion: shaker}
  inlet: {shaker_velocity_factor: 1.0}
