# Obstacles alone are no workspace: a map needs at least one region.
regions: []
obstacles:
  - name: pillar
    points: [[1, 1], [2, 1], [2, 2], [1, 2]]
