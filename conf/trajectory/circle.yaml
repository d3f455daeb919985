# Platform centre on a circle, phi fixed; quintic ramps in and out (rest to rest).
name: circle
kind: circle
centre: [0.0, 0.0]
radius: 0.01
period: 0.2          # s per revolution at full speed
orientation: 0.17453292519943295  # 10 deg
revolutions: 2.0
ramp_time: 0.05
speed: 1.0
