# Thesis Example 2 (Section 4.3, Listing 2): the classroom assistant on a partly known floor.
# The robot wanders through the classrooms until a student hands it an assignment, then searches the
# offices for a professor. A door opens on the way: a new classroom between the two (seen from the
# halls) and a new office beside office1 (seen from hall1); each makes it stop, re-synthesize with the
# room in its group, and go on. A hazardous item in front of classroom2 keeps it out of there and
# raises its flag.
spec: listing2_classroom.spec
start: classroom1
duration: 120
dt: 0.1
seed: 2
speed: 1.0
noise: 0.0
sample: 0.5
sensors: {hazardous: false, assignment: false}
events:
  - {sensor: assignment, value: true, at: 40, for: 25}
  - {sensor: hazardous, value: true, at: 80, for: 15}
hidden:
  - {name: classroom3, points: [[5.2, 6], [6.8, 6], [6.8, 10], [5.2, 10]], sensor: newClassroom,
     seen_from: [hall2]}
  - {name: office2, points: [[3, 0], [6, 0], [6, 4], [3, 4]], sensor: newOffice, seen_from: [hall1]}
