# The sensors are listed twice in the header.
map: ../maps/firefighting.map.yaml
sensors: [person]
actions: [radio]
sensors: [fire]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit kitchen
