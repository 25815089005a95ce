# Method 4o: Method 4 with the inlet moving with the distributor, U + delta'(t).
components:
  distributor: {motion: shaker}
  plate: {motion: shaker}
  box: {side_motion: shaker}
  gas: {wall_motion: shaker}
  inlet: {shaker_velocity_factor: 1.0}
