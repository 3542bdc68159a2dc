# A sensor name that starts with a digit cannot be written in a sentence.
map: ../maps/firefighting.map.yaml
sensors: [person, 2nd_fire]
actions: [radio]
---
Robot starts in porch
Do radio if and only if you are sensing person
Visit kitchen
