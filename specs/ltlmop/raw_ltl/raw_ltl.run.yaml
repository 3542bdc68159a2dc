# A run of the raw LTL project as it is (hindsight run names the LTLMoP .spec directly). An order
# comes at 5 s and is taken when the robot leaves the shelf with it; it is released at the dock.
spec: raw_ltl.spec
start: dock
duration: 40
dt: 0.1
seed: 1
speed: 1.0
noise: 0.0
sample: 0.5
sensors: {order: false}
events:
  - {sensor: order, value: true, at: 5}
  - {sensor: order, value: false, on_leaving: shelf, once: true, after: 5.5}
