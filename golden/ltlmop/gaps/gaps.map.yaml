# Made by hindsight import-ltlmop from gaps.regions (json layout), 0.01 m per pixel, y flipped (y' = 0.01 * (300 - y))
# others = others_1, others_2, others_3, others_4, others_5, others_6, others_7, others_8, others_9
regions:
  - name: office
    points: [[0, 1], [1.96, 1], [1.96, 3], [0, 3]]
  - name: lab
    points: [[2, 1], [3.96, 1], [3.96, 3], [2, 3]]
  - name: store
    points: [[4, 1], [6, 1], [6, 3], [4, 3]]
  - name: others_1
    points: [[0, 0], [3, 0], [3, 0.3], [2.8, 0.3]]
  - name: others_2
    points: [[0, 0], [2.8, 0.3], [2.8, 0.6], [2, 1], [1.96, 1], [0, 1]]
  - name: others_3
    points: [[1.96, 1], [2, 1], [2, 3], [1.96, 3]]
  - name: others_4
    points: [[2.8, 0.6], [3, 0.6], [3, 1], [2, 1]]
  - name: others_5
    points: [[3, 0], [6, 0], [6, 1], [4, 1], [3.96, 1], [3.2, 0.3]]
  - name: others_6
    points: [[3, 0], [3.2, 0.3], [3, 0.3]]
  - name: others_7
    points: [[3, 0.6], [3.2, 0.6], [3.96, 1], [3, 1]]
  - name: others_8
    points: [[3.2, 0.3], [3.96, 1], [3.2, 0.6]]
  - name: others_9
    points: [[3.96, 1], [4, 1], [4, 3], [3.96, 3]]
obstacles:
  - name: pillar
    points: [[2.8, 0.6], [3.2, 0.6], [3.2, 0.3], [2.8, 0.3]]
