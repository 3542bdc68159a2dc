# An assumption about a sensor cannot also constrain the robot's next action.
map: ../maps/firefighting.map.yaml
sensors: [fire]
actions: [radio]
---
Robot starts in porch
Always not (fire and radio)
Visit kitchen
