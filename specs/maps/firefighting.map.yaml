# LTLMoP's firefighting house, in metres. Regions in file order: the binary encoding numbers them 0..5.
# Adjacency (computed, never typed): porch-living, living-kitchen, living-hallway, kitchen-deck,
# kitchen-hallway, hallway-bedroom. The deck touches the living room only at the corner (6, 3): no door.
# The stretch between porch and deck (x 4..6) is the yard, outside the map.
regions:
  - name: porch
    points: [[0, 0], [4, 0], [4, 3], [0, 3]]
  - name: deck
    points: [[6, 0], [10, 0], [10, 3], [6, 3]]
  - name: living
    points: [[0, 3], [6, 3], [6, 7], [0, 7]]
  - name: kitchen
    points: [[6, 3], [10, 3], [10, 7], [6, 7]]
  - name: bedroom
    points: [[0, 8.5], [5, 8.5], [5, 12], [0, 12]]
  - name: hallway
    points: [[2, 7], [10, 7], [10, 8.5], [2, 8.5]]
obstacles:
  - name: fireplace
    points: [[0.2, 5.5], [1.2, 5.5], [1.2, 6.8], [0.2, 6.8]]
