# Method 4 (lab frame): as Method 3, and the side walls slide vertically with the shaker
# (tangential wall velocity delta'(t)) for the particles only, as in the paper's case files
# (Method 4/vibbubbling.mfx: bc_vw_g = 0; docs/CASE.md). Moving the gas's side walls too is the
# variant ../methods/gas_walls_slide.yaml, which is not the paper's method.
components:
  distributor: {motion: shaker}
  plate: {motion: shaker}
  box: {side_motion: shaker}
