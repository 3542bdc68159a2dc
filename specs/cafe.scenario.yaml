# The cafe (cafe.spec): a delivery is sensed for one second while the robot drives from the door to
# the counter, and a request later while it waits at the counter. Both pulses end before the robot
# reaches its next region.
spec: cafe.spec
start: door
duration: 80
dt: 0.1
seed: 2
speed: 1.0
noise: 0.0
sample: 0.5
events:
  - {sensor: delivery, value: true, at: 1, for: 1}
  - {sensor: request, value: true, at: 40, for: 1}
