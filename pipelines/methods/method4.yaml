# Method 4 (lab frame): as Method 3, and the side walls slide vertically with the shaker
# (tangential wall velocity delta'(t) for the particles and for the gas).
components:
  distributor: {motion: shaker}
  plate: {motion: shaker}
  box: {side_motion: shaker}
  gas: {wall_motion: shaker}
