# 'sense' makes an environment assumption, but radio is the robot's action.
map: ../maps/firefighting.map.yaml
sensors: [fire]
actions: [radio]
---
Robot starts in porch
If you are sensing fire then sense radio
Visit kitchen
