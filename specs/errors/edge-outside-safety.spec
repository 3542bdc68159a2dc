# 'start of' compares two steps; a goal is about one state.
map: ../maps/firefighting.map.yaml
sensors: [fire]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing fire
If start of fire then visit kitchen
