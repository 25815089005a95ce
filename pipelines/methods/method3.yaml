# Method 3 (lab frame): distributor particles and the DEM-only plate follow the shaker.
components:
  distributor: {motion: shaker}
  plate: {motion: shaker}
