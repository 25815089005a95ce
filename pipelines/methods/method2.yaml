# Method 2 (lab frame): the distributor's particles follow the shaker exactly; no plate.
components:
  distributor: {motion: shaker}
  plate: ~
  dem: {walls: [box], separating_wall: ~}
