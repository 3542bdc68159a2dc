# The classroom assistant of the thesis, Section 4.3 (Fig. 4.1), in metres: the five known regions.
# Two halls side by side; each classroom opens onto one hall, the office onto hall1. The gap
# between the classrooms (x 5..7) and the space right of office1 are walls, where new rooms appear.
regions:
  - name: hall1
    points: [[0, 4], [6, 4], [6, 6], [0, 6]]
  - name: hall2
    points: [[6, 4], [12, 4], [12, 6], [6, 6]]
  - name: classroom1
    points: [[0, 6], [5, 6], [5, 11], [0, 11]]
  - name: classroom2
    points: [[7, 6], [12, 6], [12, 11], [7, 11]]
  - name: office1
    points: [[0, 0], [3, 0], [3, 4], [0, 4]]
