# Thesis Example 3 (Section 5.4, Fig. 5.2): the restaurant waiter of Listing 3, whose sentences keep
# implicit memories. A truck shows up for 2 s only; the robot remembers it and still goes to the
# loading dock, and wears its tuxedo from then on. A customer comes in for 3 s: the robot patrols the
# dining rooms until the order is placed (1 s), then takes it to the kitchen; then once more for a
# second customer.
spec: listing3_restaurant.spec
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
