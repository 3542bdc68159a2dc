# Thesis Example 1 (Sections 3.1 and 4.2): search and rescue in a partly known building.
# The robot patrols the dangerous rooms r2, r3; a person found in r3 at 30 s is guided to the safe room
# safe1 and stays sensed there until 38 s.
# Entering the corridor r2 it sees a dangerous room danger1 beyond the map's east wall; later, in r3,
# a safe room safe1 to the north. Each discovery makes it re-synthesize (Algorithm 2): the room joins
# the map and its group, the goals are reordered depth-first (Algorithm 3), and it goes on.
spec: search_and_rescue.spec
start: r0
duration: 90
dt: 0.1
seed: 3
speed: 1.0
noise: 0.0
sample: 0.5
events:
  - {sensor: person, value: true, at: 30, for: 8}
hidden:
  - {name: danger1, points: [[6, 3], [8, 3], [8, 5], [6, 5]], sensor: dangerous_new_region, seen_from: [r2]}
  - {name: safe1, points: [[0, 8], [4, 8], [4, 10], [0, 10]], sensor: safe_new_region, seen_from: [r3]}
