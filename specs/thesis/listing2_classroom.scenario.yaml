# Thesis Example 2 (Section 4.3.3, Listing 2): the classroom assistant on a partially known map.
# The story, event by event (tests/test_classroom_run.py checks each step on the trace):
#  1. from hall1 the robot discovers new1, large: a classroom;
#  2. from hall2 it discovers new2 (large: a classroom) and right after it new3 (small: an office);
#  3. a student hands it an assignment in new2;
#  4. it searches the offices new3 and office1 and does not find the professor there;
#  5. a door opens and new4 (small: an office) appears while it carries the assignment: it
#     re-synthesizes while carrying and hands the assignment over in new4;
#  6. it goes on with classroom2, which it has not visited yet;
#  7. a hazard in front of classroom2, seen from hall2 on the way there: the flag goes up, it diverts.
# The new-region sensor classifies a region by its area (Section 4.3.2): up to 12 m² (office1's size)
# it is an office (newOffice), larger a classroom (newClassroom).
spec: listing2_classroom.spec
start: classroom1
duration: 180
dt: 0.1
seed: 2
speed: 1.0
noise: 0.0
sample: 0.5
actions: immediate
sensors: {hazardous: false, assignment: false}
size_classes:
  - {sensor: newOffice, up_to: 12}
  - {sensor: newClassroom}
events:
  - {sensor: assignment, value: true, on_arriving: new2, once: true}
  - {sensor: assignment, value: false, on_arriving: new4}
  - {sensor: hazardous, value: true, on_entering: hall2, after: 120, once: true, for: 15}
hidden:
  - {name: new1, points: [[-5, 4], [0, 4], [0, 11], [-5, 11]], seen_from: [hall1]}
  - {name: new2, points: [[12, 0], [17, 0], [17, 6], [12, 6]], seen_from: [hall2]}
  - {name: new3, points: [[8, 1], [11, 1], [11, 4], [8, 4]], seen_from: [hall2]}
  - {name: new4, points: [[3, 1], [6, 1], [6, 4], [3, 4]], seen_from: [hall1], opens_at: 66}
