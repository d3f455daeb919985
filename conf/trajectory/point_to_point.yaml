# Rest-to-rest move between any two poses (x, y in m, phi in rad).
name: point_to_point
kind: point_to_point
start: [0.0, 0.0, 0.17453292519943295]   # 10 deg
end: [0.02, 0.01, 1.0471975511965976]    # 60 deg
move_time: 0.02
profile: quintic    # quintic | sinusoidal (eq. 25's shape)
speed: 1.0
