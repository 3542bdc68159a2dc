# The battery is low for 10 s: the summary counts the charger goal's meetings while it is fine as
# vacuous (its condition false), not as met.
spec: classic_low_battery.spec
start: entrance
duration: 60
dt: 0.1
seed: 1
speed: 1.0
noise: 0.0
sample: 0.5
sensors: {low_battery: false}
events:
  - {sensor: low_battery, value: true, at: 20, for: 10}
