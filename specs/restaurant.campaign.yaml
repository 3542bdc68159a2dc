# The restaurant waiter of thesis Listing 3 (Section 5.4) over random request timings: the truck, the
# customers and their orders come at random times, for random lengths. Short pulses during a drive
# are what a discrete controller may miss; the report shows which goals suffer.
scenario: thesis/listing3_restaurant.scenario.yaml
runs: 40
seed: 1
vary:
  sensors:
    truck: {count: 1, within: [0, 100], for: [0.5, 3]}
    customer: {rate: 0.015, for: [1, 4]}
    order: {rate: 0.015, for: [0.5, 2]}
