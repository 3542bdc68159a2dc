# A warning only: the sensor smoke is declared but no sentence reads it.
map: ../maps/firefighting.map.yaml
sensors: [person, smoke]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit kitchen
