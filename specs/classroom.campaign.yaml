# The classroom assistant of thesis Listing 2 (Section 4.3.3) over random hand-over and hazard
# timings: a student hands the assignment over at a random time and it is carried for a random
# while (the scenario's own hand-over, on arriving in new2, makes way), the hazard in front of
# classroom2 comes at a random time for a random length, and the door of new4 opens at a random
# time. The report shows which goals suffer when these overlap with a re-synthesis or a drive.
scenario: thesis/listing2_classroom.scenario.yaml
runs: 40
seed: 1
vary:
  sensors:
    assignment: {count: 1, within: [10, 120], for: [5, 60]}
    hazardous: {count: 1, within: [0, 170], for: [1, 20]}
  hidden:
    new4: {opens_at: [20, 120]}
