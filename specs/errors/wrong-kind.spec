# radio is an action: the robot activates it, it is not sensed.
map: ../maps/firefighting.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
If you are sensing radio then go to kitchen
Always not bedroom unless you are sensing person
