# A warning only: the assumption reads the robot's action at the step it is chosen.
map: ../maps/firefighting.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
If you are activating radio then do not person
Visit kitchen
Infinitely often do radio
