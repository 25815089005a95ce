run:
  end_time: 0.01
components:
  shaker:
    type: motion/shaker
    amplitude: 0.001
    frequncy: 5.0
