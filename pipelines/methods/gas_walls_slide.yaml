# Variant, NOT the paper's method: the gas's side walls slide with the shaker as well (a no-slip
# wall moving at delta'(t) drags the gas next to it). The paper's case files keep the gas walls
# still (bc_vw_g = 0). Add it after a Method 4 or 4o fragment to see what the moving gas walls do:
#   extend: [scene.yaml, ../methods/method4.yaml, ../methods/gas_walls_slide.yaml]
components:
  gas: {wall_motion: shaker}
