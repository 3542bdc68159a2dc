# An assumption about the environment cannot depend on the robot's next move.
map: ../maps/firefighting.map.yaml
sensors: [person]
actions: [radio]
---
Robot starts in porch
If start of radio then sense not person
Visit kitchen
