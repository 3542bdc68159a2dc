# Thesis Example 3 run with Listing 4 (the explicit memories memo_*) beside Listing 3's run: the same
# events as listing3_restaurant.scenario.yaml. The thesis calls the listings equivalent; they differ in
# *5's dock memory (docs/memory.md, "Listing 3 against Listing 4"), which this run does not exercise:
# the robot reaches the loading dock only after the truck in both.
spec: listing4_restaurant.spec
start: entrance
duration: 150
dt: 0.1
seed: 5
speed: 1.0
noise: 0.0
sample: 0.5
sensors: {truck: false, customer: false, order: false}
events:
  - {sensor: truck, value: true, at: 6, for: 2}
  - {sensor: customer, value: true, at: 40, for: 3}
  - {sensor: order, value: true, at: 75, for: 1}
  - {sensor: customer, value: true, at: 95, for: 2}
  - {sensor: order, value: true, at: 125, for: 1}
