# A road the servo cannot play: 0.1 m of sine on a plate with 0.04 m of stroke.
name: beyond-stroke
road:
  type: sine
  amplitude: 0.1        # m
  freq: 0.5             # Hz
controllers: [passive]
duration: 1.0
settle: 0.5
