# Thesis Example 1 (Sections 3.1 and 4.2), search and rescue, over random person sightings and
# discovery orders: people are seen at random times for random lengths (the scenario's one sighting
# makes way), and each hidden room is seen from r2 or from r3, its door opening at a random time, so
# the dangerous and the safe room are found in either order, or only one of them.
scenario: search_and_rescue.scenario.yaml
runs: 40
seed: 1
vary:
  sensors:
    person: {rate: 0.03, for: [1, 10]}
  hidden:
    danger1: {opens_at: [0, 60], seen_from: [[r2], [r3]]}
    safe1: {opens_at: [0, 60], seen_from: [[r3], [r2]]}
