# The list of sensors is never closed.
map: ../maps/firefighting.map.yaml
sensors: [person, fire
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit kitchen
