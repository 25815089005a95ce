# A ball on a plate vibrating at f = 5 Hz, A = 20 m# A ball on a plate vibrating at f = 5 Hz, A = 20 mm (Gamma = A w^2 / g = 2.0): the bouncing-ball
# map of a vm (Gamma# A ball on a plate vibrating at f = 5 Hz,  = A w^r / g = 2.0): the bouncinrun:
  end_time: 0.01
components:g-ball
#A = 20 m# A ball on 
  , pl  amplitude: 0.001
 f r  eaatque vin c@y: 5.0
